// Reading a run directory back (CSV) and the verdict of a scenario's
// expectations on it.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "report/csv_reader.hpp"
#include "report/csv_recorder.hpp"
#include "report/expectations.hpp"
#include "report/run_files.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;

TEST(CsvReader, QuotedFieldsWithCommasQuotesAndNewlines) {
  const auto t = parseCsv("a,b,c\n1,\"x, \"\"y\"\"\",3\r\n4,\"two\nlines\",6\n7,8\n");
  ASSERT_EQ(t.header, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][1], "x, \"y\"");
  EXPECT_EQ(t.rows[1][1], "two\nlines");
  EXPECT_EQ(t.rows[2], (std::vector<std::string>{"7", "8", ""})) << "a cut row is padded";
  EXPECT_EQ(t.column("c"), 2u);
  EXPECT_FALSE(t.column("d").has_value());
}

TEST(CsvReader, ReadsWhatTheRecorderWrites) {
  const fs::path dir = fs::temp_directory_path() / ("mcq_csv_rt_" + std::to_string(::getpid()));
  {
    auto rec = openEventsCsv(dir.string());
    EventRecord e{1.5, "flight", "info", "phase", "explore -> homing: energy: 10 J left, \"home\" needs 5"};
    rec.append(toCsvFields(e));
  }
  const auto t = readCsvFile((dir / kEventsCsv).string());
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][*t.column("text")], "explore -> homing: energy: 10 J left, \"home\" needs 5");
  fs::remove_all(dir);
  EXPECT_THROW(readCsvFile((dir / kEventsCsv).string()), std::runtime_error);
}

class ExpectationsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mcq_expect_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    auto tel = openTelemetryCsv(dir.string());
    auto row = [&](double t, const char* phase, double explored, double soc, double dist, double repos) {
      TelemetrySample s;
      s.t_s = t;
      s.phase = phase;
      s.mission_time_s = t;
      s.explored_volume_m3 = explored;
      s.battery_soc = soc;
      s.distance_from_base_m = dist;
      s.repositions = repos;
      tel.append(toCsvFields(s));
    };
    row(0, "idle", 0, 1.0, 0, 0);
    row(10, "explore", 500, 0.9, 10, 1);
    row(20, "failsafe", 800, 0.8, 12, 2);
    row(30, "homing", 900, 0.7, 5, 2);
    row(40, "landed", 900, 0.6, 0.5, 2);
    auto ev = openEventsCsv(dir.string());
    ev.append(toCsvFields(EventRecord{20, "sim", "error", "fault_start", "lidar_dropout from 20.00 s for 2.00 s"}));
    ev.append(toCsvFields(EventRecord{21, "flight", "info", "phase", "explore -> failsafe: lidar scans lost"}));
    ev.append(toCsvFields(EventRecord{25, "sim", "error", "collision", "contact"}));
  }
  void TearDown() override { fs::remove_all(dir); }
  std::vector<ExpectationCheck> check(const ScenarioExpectations& x) { return checkExpectations(x, dir.string()); }
  fs::path dir;
};

TEST_F(ExpectationsTest, EachCheckPassesOrFailsOnTheRecord) {
  ScenarioExpectations x;
  x.outcome = "landed";
  x.min_explored_m3 = 850;
  x.max_collisions = 0;  // one collision recorded: fails
  x.min_repositions = 2;
  x.max_repositions = 1;  // 2 recorded: fails
  x.max_mission_time_s = 35;  // 40 recorded: fails
  x.min_final_soc = 0.5;
  x.max_final_distance_from_base_m = 1.0;
  x.phases = {"failsafe", "reposition"};  // reposition never seen: fails
  x.events = {"fault_start"};
  x.absent_events = {"sample_rejected"};
  x.event_texts = {"scans lost", "energy: "};  // no energy homing: fails
  const auto c = check(x);
  std::map<std::string, std::vector<bool>> by_name;
  for (const auto& k : c) by_name[k.name].push_back(k.pass);
  EXPECT_EQ(by_name["outcome"], (std::vector<bool>{true}));
  EXPECT_EQ(by_name["min_explored_m3"], (std::vector<bool>{true}));
  EXPECT_EQ(by_name["max_collisions"], (std::vector<bool>{false}));
  EXPECT_EQ(by_name["min_repositions"], (std::vector<bool>{true}));
  EXPECT_EQ(by_name["max_repositions"], (std::vector<bool>{false}));
  EXPECT_EQ(by_name["max_mission_time_s"], (std::vector<bool>{false}));
  EXPECT_EQ(by_name["min_final_soc"], (std::vector<bool>{true}));
  EXPECT_EQ(by_name["max_final_distance_from_base_m"], (std::vector<bool>{true}));
  EXPECT_EQ(by_name["phases"], (std::vector<bool>{true, false}));
  EXPECT_EQ(by_name["events"], (std::vector<bool>{true}));
  EXPECT_EQ(by_name["absent_events"], (std::vector<bool>{true}));
  EXPECT_EQ(by_name["event_texts"], (std::vector<bool>{true, false}));
  EXPECT_FALSE(allPass(c));
  const std::string v = verdictText(c);
  EXPECT_EQ(v.rfind("FAIL\n", 0), 0u) << v;
  EXPECT_NE(v.find("FAIL max_mission_time_s: mission time 40.000 s <= 35.000 s"), std::string::npos) << v;
  EXPECT_NE(v.find("FAIL phases: phase 'reposition' never seen"), std::string::npos) << v;
}

TEST_F(ExpectationsTest, AllPassingIsAPass) {
  ScenarioExpectations x;
  x.outcome = "landed";
  x.max_collisions = 1;
  x.events = {"collision"};
  const auto c = check(x);
  EXPECT_TRUE(allPass(c));
  EXPECT_EQ(verdictText(c).rfind("PASS\n", 0), 0u);
}

TEST_F(ExpectationsTest, AMissingRecordFailsEveryCheckThatNeedsIt) {
  fs::remove(dir / kTelemetryCsv);
  ScenarioExpectations x;
  x.outcome = "landed";
  x.min_final_soc = 0.1;
  x.events = {"fault_start"};
  const auto c = check(x);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_FALSE(c[0].pass);
  EXPECT_NE(c[0].detail.find("no telemetry"), std::string::npos) << c[0].detail;
  EXPECT_FALSE(c[1].pass);
  EXPECT_TRUE(c[2].pass) << "events.csv is still there";
}

TEST(Expectations, NoChecksIsNotAPass) { EXPECT_FALSE(allPass({})); }

}  // namespace
}  // namespace mcq::ground
