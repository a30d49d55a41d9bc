// The paper's exploration end to end over real DDS: in the two-branch world
// (one branch a dead end), the vehicle explores the tubes on its own,
// re-positions at least once, returns home and lands without collision, and
// its map covers >= 95 % of the truth's free volume of the tubes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <octomap/OcTree.h>

#include "../child_process.hpp"
#include "mission_harness.hpp"

namespace {

struct Coverage {
  std::size_t truth_free = 0;
  std::size_t known = 0;
  double fraction() const { return truth_free ? static_cast<double>(known) / truth_free : 0.0; }
};

// Truth free voxels below z_max (the skylight shaft above the tubes is not
// part of the tubes) that the flight map knows (free or occupied).
Coverage coverage(const std::string& truth_bt, const std::string& map_bt, double z_max) {
  octomap::OcTree truth(0.1), map(0.1);
  EXPECT_TRUE(truth.readBinary(truth_bt)) << truth_bt;
  EXPECT_TRUE(map.readBinary(map_bt)) << map_bt;
  EXPECT_DOUBLE_EQ(truth.getResolution(), map.getResolution());
  Coverage c;
  for (auto it = truth.begin_leafs(); it != truth.end_leafs(); ++it) {
    if (truth.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int n = static_cast<int>(std::lround(size / truth.getResolution()));
    // Pruned leaves stand for n^3 voxels: count each.
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const double r = truth.getResolution();
          const octomap::point3d p(static_cast<float>(it.getX() - size / 2 + (i + 0.5) * r),
                                   static_cast<float>(it.getY() - size / 2 + (j + 0.5) * r),
                                   static_cast<float>(it.getZ() - size / 2 + (k + 0.5) * r));
          if (p.z() > z_max) continue;
          ++c.truth_free;
          if (map.search(p) != nullptr) ++c.known;
        }
  }
  return c;
}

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
  const auto c = coverage(truth, o.run_dir + "/flight/map.bt", 5.0);
  std::printf("coverage: %zu of %zu truth free voxels known (%.1f %%), %u re-positions, %.0f s wall\n", c.known,
              c.truth_free, 100.0 * c.fraction(), r.status.back().repositions, r.wall_s);
  EXPECT_GE(c.fraction(), 0.95);
}

}  // namespace
