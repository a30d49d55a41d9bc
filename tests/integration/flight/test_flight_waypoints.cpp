// The control chain over real DDS: mcq_flight flies mcq_sim in lockstep
// through a short exploration of a straight tube: take-off, flight along the
// tube without collision, homing when the time budget ends, landing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "mission_harness.hpp"

namespace {

using mcq::testing::MissionRunOptions;

TEST(FlightMission, ShortMissionTakesOffExploresReturnsAndLands) {
  MissionRunOptions o;
  o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml";
  o.plan.plan_id = "short";
  o.plan.version = 1;
  o.plan.time_budget_s = 40.0;
  o.plan.max_speed_m_s = 0.8;
  o.sim_duration_s = 240.0;
  o.wall_limit = std::chrono::seconds(400);
  o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/short-mission";
  const auto r = mcq::testing::runMission(o);
  ASSERT_TRUE(r.plan_accepted) << r.plan_reason;
  ASSERT_TRUE(r.start_accepted) << r.start_reason;
  ASSERT_FALSE(r.status.empty());
  EXPECT_TRUE(r.landed) << "phases seen: " << ::testing::PrintToString(r.phases);
  EXPECT_EQ(r.collisions(), 0u);
  // It went somewhere and came back.
  double max_dist = 0.0;
  for (const auto& s : r.status) max_dist = std::max(max_dist, s.distance_from_base_m);
  EXPECT_GT(max_dist, 5.0);
  EXPECT_LT(r.status.back().distance_from_base_m, 1.5);
  EXPECT_GT(r.status.back().explored_volume_m3, 100.0);
  for (const char* ph : {"takeoff", "explore", "homing", "landing", "landed"})
    EXPECT_NE(std::find(r.phases.begin(), r.phases.end(), ph), r.phases.end()) << ph;
  EXPECT_EQ(r.flight_exit, 0);
}

}  // namespace

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Lockstep determinism of the whole system: the same seed gives the same
// mission record, sample for sample, whatever the thread scheduling and
// whenever the ground's plan and start arrive.
TEST(FlightMission, SameSeedGivesTheSameMissionRecord) {
  std::vector<std::string> logs;
  for (int run = 0; run < 2; ++run) {
    MissionRunOptions o;
    o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml";
    o.plan.plan_id = "determinism";
    o.plan.time_budget_s = 15.0;
    o.sim_duration_s = 120.0;
    o.seed = 5;
    o.wall_limit = std::chrono::seconds(300);
    o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/determinism-" + std::to_string(run);
    std::filesystem::remove_all(o.run_dir);
    const auto r = mcq::testing::runMission(o);
    ASSERT_TRUE(r.landed) << ::testing::PrintToString(r.phases);
    logs.push_back(readFile(o.run_dir + "/flight/flight_log.csv"));
  }
  ASSERT_GT(logs[0].size(), 1000u);
  // Every column must match, the sizes of D and I included (they used to
  // differ in about one run in six: saving map.bt converted the map to maximum
  // likelihood before or after a scan depending on thread timing; fixed in
  // Mapper::writeBinary, unit test MapWrite.*). Report the first differing
  // line and column, not two whole logs.
  const auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  std::istringstream a(logs[0]), b(logs[1]);
  std::string la, lb, header;
  std::getline(std::istringstream(logs[0]), header);
  const auto names = split(header);
  int line = 0;
  while (std::getline(a, la)) {
    ++line;
    ASSERT_TRUE(static_cast<bool>(std::getline(b, lb))) << "second log ends at line " << line;
    if (la == lb) continue;
    const auto fa = split(la), fb = split(lb);
    std::size_t col = 0;
    while (col < fa.size() && col < fb.size() && fa[col] == fb[col]) ++col;
    FAIL() << "first difference at line " << line << ", column " << col + 1 << " ("
           << (col < names.size() ? names[col] : std::string("?")) << "):\n  " << la << "\n  "
           << lb;
  }
  EXPECT_FALSE(static_cast<bool>(std::getline(b, lb))) << "second log is longer";
}

}  // namespace

namespace {

// The flight's longest gap between control steps (summary.txt), s; -1 if absent.
double controlGapMax_s(const std::string& run_dir) {
  std::ifstream in(run_dir + "/flight/summary.txt");
  std::string line;
  const std::string key = "control_gap_max_s: ";
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size()));
  return -1.0;
}

// The same chain paced to the wall clock: best-effort scans, no lockstep
// hold, the NMPC time cap active. Take-off, flight along the tube, homing,
// landing, no collision -- on a machine that keeps up: if the flight process
// was starved of CPU for more than 0.1 s of mission time (the simulator held
// the last rotor command meanwhile, which can flip the vehicle; seen at load
// 11-15 on 2 cores), a collision says nothing about the stack and the test is
// skipped with that reason instead of failing. Lockstep tests are immune.
TEST(FlightMission, RealTimeMissionTakesOffAndLands) {
  MissionRunOptions o;
  o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml";
  o.plan.plan_id = "realtime";
  o.plan.time_budget_s = 20.0;
  o.sim_duration_s = 90.0;
  o.realtime = true;
  o.wall_limit = std::chrono::seconds(150);
  o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/realtime";
  std::filesystem::remove_all(o.run_dir);
  const auto r = mcq::testing::runMission(o);
  ASSERT_TRUE(r.plan_accepted) << r.plan_reason;
  ASSERT_TRUE(r.start_accepted) << r.start_reason;
  const double gap_s = controlGapMax_s(o.run_dir);
  ASSERT_GE(gap_s, 0.0) << "summary.txt has no control_gap_max_s";
  if (r.collisions() > 0 && gap_s > 0.1)
    GTEST_SKIP() << "machine too loaded for a real-time run: a control gap of " << gap_s << " s (" << r.collisions()
                 << " collisions after it); run it on an idle machine";
  EXPECT_TRUE(r.landed) << ::testing::PrintToString(r.phases);
  EXPECT_EQ(r.collisions(), 0u) << "longest control gap " << gap_s << " s";
  double max_dist = 0.0;
  for (const auto& s : r.status) max_dist = std::max(max_dist, s.distance_from_base_m);
  EXPECT_GT(max_dist, 3.0);
}

}  // namespace
