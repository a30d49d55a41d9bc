// The control chain over real DDS: mcq_flight flies mcq_sim in lockstep
// through a short exploration of a straight tube: take-off, flight along the
// tube without collision, homing when the time budget ends, landing.
#include <gtest/gtest.h>

#include <algorithm>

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
