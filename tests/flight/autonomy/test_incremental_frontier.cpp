// incremental_frontier (the paper's choice) on hand-built maps: the pipeline's
// rules around Alg. 2 that are not in the explorer. The sky: no goal at the
// open top of a shaft, whose frontiers never close, without any fence; the
// rule does not bind under rock. A re-position is flown to its end when a
// frontier of D appears on the way.
#include <gtest/gtest.h>

#include <cmath>

#include "autonomy/incremental_frontier_strategy.hpp"
#include "strategy_harness.hpp"

namespace mcq::autonomy {
namespace {

using testing::buildWorld;
using testing::CellBox;
using testing::Harness;
using testing::smallMapConfig;

// A corridor closed at both ends (x in [-4, 9) m, y in [-2, 2), z in [0, 3.2))
// with a 2.4 m x 2.4 m shaft rising from its ceiling at x in [0, 2.4) m to
// z = 9.2 m. `open_top`: the cells above the shaft are unknown (the sky: no
// lidar hit there, ever); else rock, with a 1.2 m opening in the shaft's +x
// wall at z in [7.2, 8.4) m (a side passage under the rock).
void shaft(mapping::Mapper& m, bool open_top) {
  const CellBox corridor{-20, 44, -10, 9, 0, 15}, up{0, 11, -6, 5, 16, 45};
  if (open_top)
    buildWorld(m, {corridor, up}, {{0, 11, -6, 5, 46, 46}});
  else
    buildWorld(m, {corridor, up}, {{12, 12, -3, 2, 36, 41}});
}
const Eigen::Vector3d kVehicle(4.5, 0.1, 1.5);
const Eigen::Vector3d kAhead = Eigen::Vector3d::UnitX();

TEST(IncrementalFrontier, NoGoalAtTheOpenTopOfAShaft) {
  const auto cfg = smallMapConfig();
  Harness h(cfg);
  shaft(h.map(), true);
  // Alg. 2 alone (no ceiling yet): the shaft's open top is the one frontier,
  // and the choice (a re-position: too high for D).
  const explorer::ExplorationResult alone = h.update(kVehicle, kAhead);
  ASSERT_EQ(alone.kind, explorer::GoalKind::Reposition);
  EXPECT_GT(alone.goal_W.z(), 8.0) << alone.goal_W.transpose();
  // Ours: the top of the known map is the shaft's rim (its wall cells at
  // z = 9.2-9.4 m); no goal above it less the 0.6 m clearance.
  IncrementalFrontierStrategy ours;
  const ExplorationOutput out = h.step(ours, kVehicle, kAhead, 0.1);
  const double top = h.knownTop_m();
  EXPECT_NEAR(top, 9.4, 1e-6);
  EXPECT_NEAR(h.explorer().goalCeiling(), top - cfg.planner.cost.vehicle_radius_m, 1e-9);
  EXPECT_EQ(out.kind, GoalKind::None);
  EXPECT_TRUE(out.no_reachable_frontier) << "nothing but the sky is left: the exploration is over";
  // The sky's frontier is still stored (it never closes), only never a goal.
  bool sky_cluster = false;
  for (const auto& c : h.explorer().store().clusters())
    sky_cluster = sky_cluster || c.view_point_W.z() > h.explorer().goalCeiling();
  EXPECT_TRUE(sky_cluster);
  // And so for every later scan.
  for (int i = 2; i < 5; ++i) EXPECT_EQ(h.step(ours, kVehicle, kAhead, 0.1 * i).kind, GoalKind::None);
}

TEST(IncrementalFrontier, TheCeilingDoesNotBindUnderRock) {
  const auto cfg = smallMapConfig();
  Harness h(cfg);
  shaft(h.map(), false);
  IncrementalFrontierStrategy ours;
  const ExplorationOutput out = h.step(ours, kVehicle, kAhead);
  ASSERT_EQ(out.kind, GoalKind::Reposition) << out.note;
  // The side passage near the top of the capped shaft: the view point keeps
  // the clearance from the rock above, so it is under the ceiling.
  EXPECT_GT(out.goal_W.z(), 6.5) << out.goal_W.transpose();
  EXPECT_LE(out.goal_W.z(), h.explorer().goalCeiling());
  EXPECT_FALSE(out.path_W.empty());
}

// The corridor of the nearest-frontier tests: x in [-4, 9) m, open at both
// ends; frontiers at x = -4 (4.5 m behind) and x = 9 (8.5 m ahead).
void corridor(mapping::Mapper& m) {
  buildWorld(m, {{-20, 44, -10, 9, 0, 15}}, {{-21, -21, -10, 9, 0, 15}, {45, 45, -10, 9, 0, 15}});
}

TEST(IncrementalFrontier, ARepositionIsFlownToItsEndWhenAFrontierOfDAppears) {
  const auto cfg = smallMapConfig();
  Harness h(cfg);
  corridor(h.map());
  IncrementalFrontierStrategy ours;
  const Eigen::Vector3d p(0.5, 0.1, 1.5);
  // Travelling across the corridor: both ends out of theta, D empty, Eq. 3
  // picks the nearer end (-x) as a re-position.
  const ExplorationOutput first = h.step(ours, p, Eigen::Vector3d::UnitY(), 0.0);
  ASSERT_EQ(first.kind, GoalKind::Reposition) << first.note;
  ASSERT_LT(first.goal_W.x(), -2.5) << first.goal_W.transpose();
  // Turned towards +x: Alg. 2 now has the +x end in D, but the re-position
  // is kept (its frontier is still one and it is not reached).
  const ExplorationOutput second = h.step(ours, p, kAhead, 0.1);
  EXPECT_GE(second.frontiers_direct, 1u);
  EXPECT_EQ(second.kind, GoalKind::Reposition);
  EXPECT_NEAR((second.goal_W - first.goal_W).norm(), 0.0, 1e-9);
  EXPECT_FALSE(second.new_goal);
  // Reached: the choice is Alg. 2's again.
  const Eigen::Vector3d there = first.goal_W;
  const ExplorationOutput third = h.step(ours, there + Eigen::Vector3d(1.0, 0.0, 0.0), kAhead, 0.2);
  EXPECT_EQ(third.kind, GoalKind::Direct) << third.note;
  EXPECT_GT(third.goal_W.x(), 7.0);
}

}  // namespace
}  // namespace mcq::autonomy
