// Alg. 2 classification and selection (least alpha in D, Eq. 3 in I), segment
// check and inaccessible marking on a hand-built corridor with a vertical shaft.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "explorer/explorer.hpp"
#include "map_builder.hpp"

namespace mcq::explorer {
namespace {

using testing::addBox;
using testing::addWalls;
using testing::CellBox;

// Corridor 20 m (x) x 6 m (y) x 2 m (z), walled, open at both x ends; a shaft
// 1 m x 1.2 m rising from its ceiling at x = -4..-3 m up to z = 6.2 m, open on top.
// Frontier clusters (2 m cubes): 3 at the +x end (y cubes 0,1,2), 3 at the -x end,
// 1 at the top of the shaft.
const CellBox kCorridor{-50, 49, 0, 29, 0, 9};
const CellBox kShaft{-20, -16, 2, 7, 10, 30};
const Eigen::Vector3d kVehicle = testing::cellCentre(0, 5, 4);  // (0.1, 1.1, 0.9)

struct World {
  std::vector<octomap::OcTreeKey> free, occ;
  void build(const std::vector<CellBox>& obstacles = {}) {
    addBox(free, kCorridor);
    addBox(free, kShaft);
    const bool corridor_open[6] = {true, true, false, false, false, false};
    const bool shaft_open[6] = {false, false, false, false, true, true};
    std::vector<octomap::OcTreeKey> walls;
    addWalls(walls, kCorridor, corridor_open);
    addWalls(walls, kShaft, shaft_open);
    std::set<octomap::OcTreeKey, bool (*)(const octomap::OcTreeKey&, const octomap::OcTreeKey&)>
        freeset(free.begin(), free.end(), [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
          return std::lexicographical_compare(&a.k[0], &a.k[0] + 3, &b.k[0], &b.k[0] + 3);
        });
    for (const auto& k : walls)
      if (!freeset.count(k)) occ.push_back(k);  // the shaft opens the ceiling
    for (const auto& b : obstacles) addBox(occ, b);
  }
};

mapping::Mapper& mapOf(mapping::Mapper& m, const std::vector<CellBox>& obstacles = {}) {
  World w;
  w.build(obstacles);
  m.insertCells(w.free, w.occ);
  return m;
}

Explorer::Config baseConfig() {
  Explorer::Config c;  // n = 3, r = 2 m, theta = 90 deg, h_r = 1.5 m
  c.segment.vehicle_radius_m = 0.6;
  return c;
}

TEST(Selection, ClassifiesDAndIAndPicksTheLeastAlphaClusterAhead) {
  mapping::Mapper m;
  mapOf(m);
  Explorer e(baseConfig());
  const auto r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  EXPECT_EQ(r.num_clusters, 7u);
  EXPECT_EQ(r.num_direct, 3u);    // the +x end
  EXPECT_EQ(r.num_indirect, 4u);  // the -x end (behind) and the shaft (too high)
  ASSERT_EQ(r.kind, GoalKind::Direct);
  // The +x cluster straight ahead (y cube 0): goal x = 9.9, y within the cube.
  EXPECT_NEAR(r.goal_W.x(), 9.9, 1e-6);
  EXPECT_LT(r.goal_W.y(), 2.0);
  EXPECT_LT(r.alpha_rad, 0.05);
  for (const auto& c : e.classified()) {
    if (c.direct) {
      EXPECT_GE(c.alpha_rad, r.alpha_rad);
    }
    EXPECT_EQ(c.direct, c.cluster.view_point_W.x() > 9.0) << c.cluster.view_point_W.transpose();
    // View points are free cells near their cluster's centroid.
    EXPECT_LT((c.cluster.view_point_W - c.cluster.centroid_W).norm(), 0.35);
  }
}

TEST(Selection, MarkedInaccessibleClustersAreSkippedThenRepositionByEq3) {
  mapping::Mapper m;
  mapOf(m);
  Explorer::Config cfg = baseConfig();
  cfg.w_alpha = 1.0;
  cfg.w_height = 0.0;
  cfg.w_distance = 1.0;
  Explorer e(cfg);
  auto r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  ASSERT_EQ(r.kind, GoalKind::Direct);
  const ClusterId first = r.cluster_id;
  ASSERT_TRUE(e.markInaccessible(first));
  r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.1);
  ASSERT_EQ(r.kind, GoalKind::Direct);
  EXPECT_NE(r.cluster_id, first);
  EXPECT_GT(r.goal_W.y(), 2.0);  // next least alpha: the middle +x cluster
  EXPECT_EQ(r.num_inaccessible, 1u);
  // By position: the remaining +x cluster.
  ASSERT_TRUE(e.markInaccessible(r.goal_W));
  r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.2);
  ASSERT_EQ(r.kind, GoalKind::Direct);
  ASSERT_TRUE(e.markInaccessible(r.cluster_id));
  // D is empty now: a dead end. Eq. 3 with W = (1, 0, 1):
  // shaft top: alpha = acos(-3.7/6.38) = 2.19 rad, d = 6.38 m -> C = 8.6;
  // -x end: alpha ~ 3.1 rad, d ~ 10 m -> C ~ 13.1. The shaft wins.
  r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.3);
  EXPECT_EQ(r.num_direct, 0u);
  EXPECT_EQ(r.num_inaccessible, 3u);
  ASSERT_EQ(r.kind, GoalKind::Reposition);
  EXPECT_GT(r.goal_W.z(), 6.0);
  EXPECT_NEAR(r.cost, 8.57, 0.1);
  for (const auto& c : e.classified()) EXPECT_GE(c.cost, r.cost);
  // A heavy height weight sends it to the -x end instead (the nearest, y cube 0).
  Explorer::Config h = cfg;
  h.w_alpha = 0.0;
  h.w_height = 10.0;
  Explorer e2(h);
  e2.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  for (const auto& c : e2.classified())
    if (c.direct) e2.markInaccessible(c.cluster.id);
  r = e2.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.1);
  ASSERT_EQ(r.kind, GoalKind::Reposition);
  EXPECT_NEAR(r.goal_W.x(), -9.9, 1e-6);
  EXPECT_LT(r.goal_W.y(), 2.0);
  EXPECT_NEAR(r.cost, (r.goal_W - kVehicle).norm() + 10.0 * std::abs(r.goal_W.z() - kVehicle.z()),
              1e-9);
}

TEST(Selection, InaccessibleMarkIsLiftedWhenTheMapAroundItChanges) {
  mapping::Mapper m;
  mapOf(m);
  Explorer::Config cfg = baseConfig();
  cfg.unmark_after_changes = 5;
  Explorer e(cfg);
  auto r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  const ClusterId id = r.cluster_id;
  e.markInaccessible(id);
  m.resetChangeDetection();
  r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.1);
  EXPECT_NE(r.cluster_id, id);
  // New cells beyond the +x end, inside that cluster's cube (x 8..10 m, y 0..2 m).
  std::vector<octomap::OcTreeKey> more, none;
  addBox(more, {50, 50, 1, 8, 1, 8});
  m.insertCells(more, none);
  r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.2);
  EXPECT_EQ(r.num_inaccessible, 0u);
  ASSERT_NE(e.store().cluster(id), nullptr);
  EXPECT_FALSE(e.store().cluster(id)->inaccessible);
  EXPECT_FALSE(e.markInaccessible(ClusterId{12345}));
}

TEST(Selection, AnObstacleOnTheStraightSegmentMovesTheClusterToI) {
  // A pillar (x 4.0..4.6 m, y 0.6..1.4 m, full height) hides the cluster straight
  // ahead; the middle and far +x clusters stay directly accessible.
  mapping::Mapper m;
  mapOf(m, {CellBox{20, 22, 3, 6, 0, 9}});
  Explorer::Config cfg = baseConfig();
  cfg.segment.vehicle_radius_m = 0.3;
  Explorer e(cfg);
  const auto r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  EXPECT_EQ(r.num_direct, 2u);
  ASSERT_EQ(r.kind, GoalKind::Direct);
  EXPECT_GT(r.goal_W.y(), 2.0);
  EXPECT_LT(r.goal_W.y(), 4.0);
  // A wall across the whole corridor: nothing is direct, re-position by Eq. 3.
  mapping::Mapper m2;
  mapOf(m2, {CellBox{20, 20, 0, 29, 0, 9}});
  Explorer e2(cfg);
  const auto r2 = e2.update(m2, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  EXPECT_EQ(r2.num_direct, 0u);
  EXPECT_EQ(r2.kind, GoalKind::Reposition);
}

TEST(Selection, HeightBoundAndZeroVelocity) {
  mapping::Mapper m;
  mapOf(m);
  Explorer::Config cfg = baseConfig();
  cfg.max_height_diff_m = 10.0;
  cfg.fov_theta_rad = 2.0 * M_PI;  // everything in view
  Explorer e(cfg);
  auto r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  // The shaft top is in D now only if its straight segment is clear: it is not
  // (the corridor ceiling is in the way), so it stays in I.
  EXPECT_EQ(r.num_direct, 6u);
  // No direction of travel: all alphas are 0, nearest D cluster wins the tie.
  r = e.update(m, kVehicle, Eigen::Vector3d::Zero(), 0.1);
  EXPECT_EQ(r.alpha_rad, 0.0);
  ASSERT_EQ(r.kind, GoalKind::Direct);
  double nearest = 1e9;
  for (const auto& c : e.classified())
    if (c.direct) nearest = std::min(nearest, c.distance_m);
  EXPECT_DOUBLE_EQ((r.goal_W - kVehicle).norm(), nearest);
}

TEST(Selection, DReachesOnlyToTheConfiguredRange) {
  // The +x end's clusters are 9.8 m ahead: in D with no reach or a 12 m one,
  // in I (and the choice a re-position) with a 5 m one.
  for (const double reach : {0.0, 12.0, 5.0}) {
    mapping::Mapper m;
    mapOf(m);
    Explorer::Config cfg = baseConfig();
    cfg.max_direct_distance_m = reach;
    Explorer e(cfg);
    const auto r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
    EXPECT_EQ(r.num_direct, reach == 5.0 ? 0u : 3u) << reach;
    EXPECT_EQ(r.kind, reach == 5.0 ? GoalKind::Reposition : GoalKind::Direct) << reach;
    for (const auto& c : e.classified()) {
      if (c.direct) {
        EXPECT_TRUE(reach <= 0.0 || c.distance_m <= reach);
      }
    }
  }
}

TEST(Selection, ClustersAboveTheGoalCeilingAreNeitherDNorI) {
  mapping::Mapper m;
  mapOf(m);
  Explorer e(baseConfig());
  auto r = e.update(m, kVehicle, -Eigen::Vector3d::UnitY(), 0.0);  // nothing ahead: Eq. 3 over all
  EXPECT_EQ(r.num_direct + r.num_indirect, 7u);
  e.setGoalCeiling(3.0);  // under the shaft's top (z = 6.2 m), over the corridor (2 m)
  r = e.update(m, kVehicle, -Eigen::Vector3d::UnitY(), 0.1);
  EXPECT_EQ(r.num_above_ceiling, 1u);
  EXPECT_EQ(r.num_direct + r.num_indirect, 6u);
  for (const auto& c : e.classified()) EXPECT_LE(c.cluster.view_point_W.z(), 3.0);
  EXPECT_LE(r.goal_W.z(), 3.0);
  EXPECT_EQ(e.store().numClusters(), 7u) << "the shaft's frontier stays stored, only not a goal";
}

TEST(Selection, NoFrontiersNoGoal) {
  mapping::Mapper m;
  Explorer e;
  const auto r = e.update(m, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0.0);
  EXPECT_EQ(r.kind, GoalKind::None);
  EXPECT_EQ(r.num_clusters, 0u);
}

}  // namespace
}  // namespace mcq::explorer
