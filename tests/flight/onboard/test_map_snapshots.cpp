// Map snapshots for coverage-over-time studies: map_SSSSS.bt every S s of
// mission time from the start command, each the map of every scan stamped at
// most S (written before the first later scan is mapped), none after the
// mission's end, written atomically.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>

#include "onboard/flight_recorder.hpp"
#include "onboard_harness.hpp"

namespace fs = std::filesystem;

namespace {

using mcq::onboard::InlineJobRunner;
using mcq::testing::OnboardBench;

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::set<std::string> filesIn(const fs::path& dir) {
  std::set<std::string> names;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

class MapSnapshots : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("mcq_snapshots_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  mcq::onboard::OnboardConfig config(double every_s) const {
    mcq::onboard::OnboardConfig c;
    c.recorder.log_dir = dir.string();
    c.recorder.map_snapshot_every_s = every_s;
    return c;
  }
  fs::path dir;
};

TEST_F(MapSnapshots, NamesAreTheMissionSecondInFiveDigits) {
  EXPECT_EQ(mcq::onboard::mapSnapshotPath("log", 60), "log/map_snapshots/map_00060.bt");
  EXPECT_EQ(mcq::onboard::mapSnapshotPath("log", 1800), "log/map_snapshots/map_01800.bt");
}

TEST_F(MapSnapshots, AnIntervalBelowOneSecondOrNegativeIsRefused) {
  mcq::onboard::FlightRecorderConfig c;
  c.map_snapshot_every_s = 0.5;
  EXPECT_THROW(mcq::onboard::validate(c), std::invalid_argument);
  c.map_snapshot_every_s = -1.0;
  EXPECT_THROW(mcq::onboard::validate(c), std::invalid_argument);
  c.map_snapshot_every_s = 0.0;
  EXPECT_NO_THROW(mcq::onboard::validate(c));
}

// Started at t = 0.1 s, scans every 0.1 s: the snapshot of mission second 1
// is the map of the scans up to t = 1.1 s, written when the scan of 1.2 s is
// mapped; the vehicle moves, so every scan changes the map.
TEST_F(MapSnapshots, EachSnapshotIsTheMapOfTheScansUpToItsSecondAndNoneFollowTheEnd) {
  InlineJobRunner runner;
  OnboardBench bench(runner, config(1.0));
  bench.takeOff();
  const fs::path snaps = dir / "map_snapshots";
  const auto flyMoving = [&](double t0, double t1) {
    for (long n = std::lround(t0 / 0.005); n < std::lround(t1 / 0.005); ++n) {
      const double t = 0.005 * static_cast<double>(n);
      bench.p_W.x() = 0.5 * t;
      bench.step(t);
    }
  };
  flyMoving(1.0, 1.15);
  EXPECT_TRUE(filesIn(snaps).empty()) << "nothing before mission second 1";
  ASSERT_TRUE(bench.onboard().writeMap((dir / "before_1.2.bt").string()));
  flyMoving(1.15, 1.2);
  EXPECT_TRUE(filesIn(snaps).empty()) << "the scan of second 1 (t = 1.1 s) may still come in";
  flyMoving(1.2, 1.205);
  ASSERT_EQ(filesIn(snaps), (std::set<std::string>{"map_00001.bt"}));
  EXPECT_EQ(bytes(snaps / "map_00001.bt"), bytes(dir / "before_1.2.bt")) << "the map of the scans up to 1.1 s";
  ASSERT_TRUE(bench.onboard().writeMap((dir / "after_1.2.bt").string()));
  EXPECT_NE(bytes(snaps / "map_00001.bt"), bytes(dir / "after_1.2.bt")) << "the scan of 1.2 s is not in it";

  flyMoving(1.205, 3.3);
  EXPECT_EQ(filesIn(snaps), (std::set<std::string>{"map_00001.bt", "map_00002.bt", "map_00003.bt"}));

  // Land: the mission ends once the landing is confirmed; the snapshots due
  // by then are written, none after.
  ASSERT_TRUE(bench.onboard().command(mcq::mission::CommandKind::Land, "test", 3.3).accepted);
  bench.fly(3.3, 9.0);
  ASSERT_TRUE(bench.onboard().missionOver());
  const auto* end = bench.out.find("mission_end");
  ASSERT_NE(end, nullptr);
  std::set<std::string> expected;
  for (long k = 1; static_cast<double>(k) <= end->t_s - 0.1 + 1e-6; ++k)
    expected.insert(fs::path(mcq::onboard::mapSnapshotPath("", k)).filename().string());
  EXPECT_GE(expected.size(), 4u) << "the landing took at least a second";
  EXPECT_LE(expected.size(), 6u) << "mission end at " << end->t_s << " s";
  EXPECT_EQ(filesIn(snaps), expected) << "mission end at " << end->t_s << " s";
}

TEST_F(MapSnapshots, OffByDefault) {
  InlineJobRunner runner;
  OnboardBench bench(runner, config(0.0));
  bench.takeOff();
  bench.fly(1.0, 3.0);
  EXPECT_FALSE(fs::exists(dir / "map_snapshots"));
  EXPECT_TRUE(fs::exists(dir / "flight_log.csv"));
}

}  // namespace
