// The soak's check of a run folder (ground/report/soak_check.hpp) on run
// folders written here: a good one passes; a lost telemetry row, a failed
// process, a failed verdict, a crash in a log and a missing file are each named.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "report/soak_check.hpp"

namespace fs = std::filesystem;
using mcq::ground::soakProblems;

namespace {

class SoakCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcq-soak-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "flight");
    fs::create_directories(dir_ / "logs");
    write("summary.txt", "scenario: x\nverdict: PASS\nexit_sim: 0\nexit_flight: 0\nexit_map: not run\n");
    write("flight/status_log.csv", "seq,t_s,phase\n1,0,takeoff\n2,0.5,takeoff\n3,1,explore\n4,1.5,landed\n5,1.505,landed\n");
    // The recorder ended at the first "landed": the last on-board row is after it.
    write("telemetry.csv", "t_s,phase\n0,takeoff\n0.5,takeoff\n1,explore\n1.5,landed\n");
    write("logs/flight.log", "[flight] [info] mission landed\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& rel, const std::string& text) { std::ofstream(dir_ / rel) << text; }
  std::string joined() {
    std::string all;
    for (const auto& p : soakProblems(dir_.string())) all += p + "\n";
    return all;
  }
  fs::path dir_;
};

}  // namespace

TEST_F(SoakCheck, AGoodRunHasNoProblem) { EXPECT_EQ(joined(), ""); }

TEST_F(SoakCheck, ARowLostOnTheWayIsNamedWithItsTime) {
  write("telemetry.csv", "t_s,phase\n0,takeoff\n1,explore\n1.5,landed\n");
  EXPECT_NE(joined().find("1 of the flight's on-board statuses missing from telemetry.csv (the first at t_s 0.5)"),
            std::string::npos)
      << joined();
}

TEST_F(SoakCheck, AProcessThatFailedIsNamed) {
  write("summary.txt", "verdict: PASS\nexit_sim: 0\nexit_flight: 137\n");
  EXPECT_NE(joined().find("flight exited 137"), std::string::npos) << joined();
}

TEST_F(SoakCheck, AFailedVerdictIsNamed) {
  write("summary.txt", "verdict: FAIL (2 of 6 checks)\nexit_sim: 0\n");
  EXPECT_NE(joined().find("verdict: FAIL (2 of 6 checks)"), std::string::npos) << joined();
}

TEST_F(SoakCheck, ACrashInALogIsNamedWithItsLine) {
  write("logs/sim.console.log", "ok\n==123==ERROR: AddressSanitizer: heap-use-after-free\n");
  EXPECT_NE(joined().find("logs/sim.console.log:2: AddressSanitizer"), std::string::npos) << joined();
}

TEST_F(SoakCheck, MissingFilesAreNamed) {
  fs::remove(dir_ / "summary.txt");
  fs::remove(dir_ / "flight" / "status_log.csv");
  const auto all = joined();
  EXPECT_NE(all.find("no summary.txt"), std::string::npos) << all;
  EXPECT_NE(all.find("status_log.csv"), std::string::npos) << all;
}

TEST_F(SoakCheck, NoRunFolderIsNamed) {
  const auto p = soakProblems((dir_ / "absent").string());
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("no run folder"), std::string::npos);
}
