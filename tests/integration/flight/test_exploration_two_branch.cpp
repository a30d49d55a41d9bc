// The paper's exploration end to end over real DDS: in the two-branch world
// (one branch a dead end), the vehicle explores the tubes on its own,
// re-positions at least once, returns home and lands without collision, and
// its map covers >= 95 % of the truth's free volume of the tubes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../child_process.hpp"
#include "mission_harness.hpp"
#include "report/map_coverage.hpp"

namespace {

TEST(ExplorationMission, TwoBranchWorldExploredWithRepositionAndReturn) {
  mcq::testing::MissionRunOptions o;
  o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/two-branch.yaml";
  o.plan.plan_id = "two-branch";
  o.plan.version = 1;
  o.plan.time_budget_s = 600.0;
  o.plan.max_speed_m_s = 1.0;
  // The tubes, not the skylight shaft above them (it is the way in).
  o.plan.geofence.enabled = true;
  o.plan.geofence.min_W = Eigen::Vector3d(-20, -60, -20);
  o.plan.geofence.max_W = Eigen::Vector3d(130, 50, 3.5);
  o.sim_duration_s = 1200.0;
  o.wall_limit = std::chrono::seconds(900);
  o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/two-branch";
  std::filesystem::remove_all(o.run_dir);
  const auto r = mcq::testing::runMission(o);
  ASSERT_TRUE(r.plan_accepted) << r.plan_reason;
  ASSERT_TRUE(r.start_accepted) << r.start_reason;
  ASSERT_FALSE(r.status.empty());
  EXPECT_TRUE(r.landed) << ::testing::PrintToString(r.phases);
  EXPECT_EQ(r.collisions(), 0u);
  EXPECT_GE(r.status.back().repositions, 1u);
  EXPECT_LT(r.status.back().distance_from_base_m, 1.5);

  // Coverage against the simulator's exported truth at the map's resolution.
  const std::string truth = o.run_dir + "/truth.bt";
  mcq::testing::ChildProcess exp({MCQ_SIM_BIN, "--world", o.world, "--export-truth", truth, "--resolution", "0.2"},
                                 o.run_dir + "/truth.log");
  ASSERT_EQ(exp.wait(std::chrono::seconds(120)), 0);
  // Truth free voxels below z = 5 m (the skylight shaft above the tubes is
  // not part of the tubes) that the flight map knows (free or occupied).
  mcq::ground::CoverageOptions co;
  co.count_occupied = false;
  co.z_max_m = 5.0;
  const auto cells = mcq::ground::TruthCells::load(truth, co);
  const std::size_t known = cells.knownIn(o.run_dir + "/flight/map.bt");
  const double fraction = static_cast<double>(known) / static_cast<double>(cells.size());
  std::printf("coverage: %zu of %zu truth free voxels known (%.1f %%), %u re-positions, %.0f s wall\n", known,
              cells.size(), 100.0 * fraction, r.status.back().repositions, r.wall_s);
  EXPECT_GE(fraction, 0.95);
}

}  // namespace
