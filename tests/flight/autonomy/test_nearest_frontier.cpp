// nearest_frontier (Yamauchi 1997) on hand-built maps: the goal is the
// frontier of least path cost on the D*+ cost layer, not the least-angle one
// (the paper's Alg. 2) nor the nearest in a straight line.
#include <gtest/gtest.h>

#include "autonomy/incremental_frontier_strategy.hpp"
#include "autonomy/nearest_frontier_strategy.hpp"
#include "strategy_harness.hpp"

namespace mcq::autonomy {
namespace {

using testing::buildWorld;
using testing::CellBox;
using testing::Harness;
using testing::smallMapConfig;

// Corridor x in [-4, 9) m, y in [-2, 2), z in [0, 3.2), open at both ends
// (unknown beyond): frontiers at x = -4 (4.5 m behind the vehicle) and at
// x = 9 (8.5 m ahead).
void corridor(mapping::Mapper& m) {
  buildWorld(m, {{-20, 44, -10, 9, 0, 15}}, {{-21, -21, -10, 9, 0, 15}, {45, 45, -10, 9, 0, 15}});
}
const Eigen::Vector3d kVehicle(0.5, 0.1, 1.5);
const Eigen::Vector3d kAhead = Eigen::Vector3d::UnitX();

TEST(NearestFrontier, PicksTheNearestByPathNotTheLeastAngle) {
  const auto cfg = smallMapConfig();
  {
    // The paper's choice: the frontier ahead (least alpha in D).
    Harness h(cfg);
    corridor(h.map());
    IncrementalFrontierStrategy ours;
    const ExplorationOutput out = h.step(ours, kVehicle, kAhead);
    ASSERT_EQ(out.kind, GoalKind::Direct) << out.note;
    EXPECT_GT(out.goal_W.x(), 7.0) << out.goal_W.transpose();
  }
  Harness h(cfg);
  corridor(h.map());
  NearestFrontierStrategy nearest;
  const ExplorationOutput out = h.step(nearest, kVehicle, kAhead);
  ASSERT_NE(out.kind, GoalKind::None) << out.note;
  EXPECT_LT(out.goal_W.x(), -2.5) << out.goal_W.transpose();
  // Behind the vehicle: outside Alg. 2's D, so flown (and counted) as a re-position.
  EXPECT_EQ(out.kind, GoalKind::Reposition);
  ASSERT_FALSE(out.path_W.empty());
  EXPECT_NEAR((out.path_W.back() - out.goal_W).norm(), 0.0, 0.5);
  EXPECT_TRUE(out.new_goal);
}

// Two parallel corridors along x, 4 m wide, a 1.2 m wall between them, joined
// by a cross corridor at x in [16, 20) m. The vehicle is in corridor 1 (y in
// [0, 4)), closed at x = -2. Frontier B: corridor 2's open -x end, 5.6 m away in
// a straight line but about 38 m by path. Frontier A: a 2 m gap in corridor 1's
// -y wall at x in [8, 10), 9 m away by path and in a straight line.
void twoCorridors(mapping::Mapper& m) {
  const CellBox c1{-10, 99, 0, 19, 0, 15}, c2{-10, 99, 26, 45, 0, 15}, cross{80, 99, 0, 45, 0, 15};
  buildWorld(m, {c1, c2, cross}, {{-11, -11, 26, 45, 0, 15}, {40, 49, -1, -1, 0, 15}});
}

TEST(NearestFrontier, PathLengthNotStraightLineDistance) {
  Harness h(smallMapConfig());
  twoCorridors(h.map());
  const Eigen::Vector3d p(0.0, 2.0, 1.5);
  NearestFrontierStrategy nearest;
  const ExplorationOutput out = h.step(nearest, p, kAhead);
  ASSERT_NE(out.kind, GoalKind::None) << out.note;
  // A (the wall gap at y = 0), not B (x = -2, y = 7.2).
  EXPECT_NEAR(out.goal_W.x(), 9.0, 1.5) << out.goal_W.transpose();
  EXPECT_LT(out.goal_W.y(), 2.0) << out.goal_W.transpose();
  EXPECT_LT(pathLength_m(out.path_W), 15.0);
  // Every frontier priced by one search of the cost layer; D*+ planned A only.
  EXPECT_EQ(h.searches(), 1);
}

TEST(NearestFrontier, KeepsItsGoalUntilReachedThenChoosesAgain) {
  Harness h(smallMapConfig());
  corridor(h.map());
  NearestFrontierStrategy nearest;
  const ExplorationOutput first = h.step(nearest, kVehicle, kAhead, 0.0);
  ASSERT_NE(first.kind, GoalKind::None);
  // A little closer to the -x end, heading -x: the same goal, repaired.
  const ExplorationOutput kept = h.step(nearest, kVehicle + Eigen::Vector3d(-0.5, 0, 0), -kAhead, 0.1);
  EXPECT_FALSE(kept.new_goal);
  EXPECT_EQ(kept.goal_W, first.goal_W);
  // The whole -x end seen (its cells known, walled): the goal is gone, the
  // other end is the only frontier left.
  std::vector<octomap::OcTreeKey> wall;
  for (int y = -10; y <= 9; ++y)
    for (int z = 0; z <= 15; ++z) wall.push_back(explorer::testing::cellKey(-21, y, z));
  h.map().insertCells({}, wall);
  const ExplorationOutput next = h.step(nearest, kVehicle, -kAhead, 0.2);
  ASSERT_NE(next.kind, GoalKind::None) << next.note;
  EXPECT_TRUE(next.new_goal);
  EXPECT_GT(next.goal_W.x(), 7.0) << next.goal_W.transpose();
}

TEST(NearestFrontier, PathCostsAreTheCostLayersShortestPaths) {
  Harness h(smallMapConfig());
  twoCorridors(h.map());
  planner::CostMap& layer = h.sharedCostLayer();
  const Eigen::Vector3d p(0.0, 2.0, 1.5);
  const planner::CellIndex near = layer.cellOf({6.0, 2.0, 1.5}), far = layer.cellOf({6.0, 7.2, 1.5});
  bool capped = true;
  const auto c = pathCostsFrom(layer, p, 1.0, {near, far, layer.cellOf({6.0, 4.6, 1.5})}, 1000000, capped);
  EXPECT_FALSE(capped);
  // 6 m of free cells straight ahead: cost >= 1 per metre, the risk layer adds
  // up to C_u / (d + 1) in a 4 m corridor (about 2 per metre at its centre).
  EXPECT_GE(c[0], 6.0 - 0.4);
  EXPECT_LT(c[0], 3.0 * 6.0);
  // Corridor 2 by the cross corridor: at least 2 * 16 m + 5 m of path.
  EXPECT_GT(c[1], 36.0);
  // Inside the wall: never reached.
  EXPECT_FALSE(std::isfinite(c[2]));
  // A cap reached before the far target: capped, the far one not priced.
  const auto d = pathCostsFrom(layer, p, 1.0, {near, far}, 2000, capped);
  EXPECT_TRUE(capped);
  EXPECT_FALSE(std::isfinite(d[1]));
}

TEST(NearestFrontier, NoFrontierLeftEndsExploration) {
  Harness h(smallMapConfig());
  buildWorld(h.map(), {{-20, 44, -10, 9, 0, 15}}, {});  // closed box
  NearestFrontierStrategy nearest;
  const ExplorationOutput out = h.step(nearest, kVehicle, kAhead);
  EXPECT_EQ(out.kind, GoalKind::None);
  EXPECT_TRUE(out.no_reachable_frontier);
}

}  // namespace
}  // namespace mcq::autonomy
