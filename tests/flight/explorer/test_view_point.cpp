// View points with the vehicle's clearance (explorer/view_point.hpp), on a
// hand-built corridor whose ceiling has a hole of unknown cells: the frontier
// cells under it cluster at the ceiling, so the centroid cell is a few tenths
// of a metre from the ceiling's occupied cells. Without the clearance that view
// point fails Alg. 2's own segment check (its 0.6 m probes reach the ceiling):
// the cluster straight ahead is not directly accessible, D is empty and the
// vehicle re-positions at a dead end that is none; and D*+ can only aim at a
// cell it snaps up to 2 m away, where the vehicle may never come within the
// known radius of the cluster (the straight tube's dithering under the ceiling).
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "explorer/explorer.hpp"
#include "map_builder.hpp"

namespace mcq::explorer {
namespace {

using testing::addBox;
using testing::addWalls;
using testing::cellKey;
using testing::CellBox;

// Corridor x in [0, 10) m, y in [-1.4, 1.6), z in [0, 3), walled all round
// except the ceiling over x in [4, 6), y in [-0.4, 0.6): there the cells above
// the corridor are unknown, so the top layer (z = 2.9 m) under the hole is
// frontier (away from the hole's rim, next to the ceiling cells).
const CellBox kCorridor{0, 49, -7, 7, 0, 14};
const CellBox kHole{20, 29, -2, 2, 15, 15};
const Eigen::Vector3d kVehicle(1.1, 0.1, 1.5);

std::vector<octomap::OcTreeKey> buildMap(mapping::Mapper& m) {
  std::vector<octomap::OcTreeKey> free, walls, occ;
  addBox(free, kCorridor);
  const bool closed[6] = {false, false, false, false, false, false};
  addWalls(walls, kCorridor, closed);
  for (const auto& k : walls) {
    const int x = k[0] - 32768, y = k[1] - 32768, z = k[2] - 32768;
    if (x >= kHole.x0 && x <= kHole.x1 && y >= kHole.y0 && y <= kHole.y1 && z == kHole.z0) continue;
    occ.push_back(k);
  }
  m.insertCells(free, occ);
  return occ;
}

double clearanceOf(const Eigen::Vector3d& p, const std::vector<octomap::OcTreeKey>& occ) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& k : occ) {
    const Eigen::Vector3d c((k[0] - 32768 + 0.5) * 0.2, (k[1] - 32768 + 0.5) * 0.2, (k[2] - 32768 + 0.5) * 0.2);
    best = std::min(best, (c - p).norm());
  }
  return best;
}

Explorer::Config config(double clearance_m) {
  Explorer::Config c;  // n = 3, r = 2 m, theta = 90 deg, h_r = 1.5 m, segment probes 0.6 m
  c.view_point_clearance_m = clearance_m;
  return c;
}

struct Flight {
  ExplorationResult r;
  std::vector<ClassifiedCluster> hole;  // the clusters under the hole
};

Flight fly(double clearance_m, std::vector<octomap::OcTreeKey>* occ_out = nullptr) {
  mapping::Mapper m;
  const auto occ = buildMap(m);
  if (occ_out) *occ_out = occ;
  Explorer e(config(clearance_m));
  Flight run;
  run.r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  for (const auto& c : e.classified())
    if (c.cluster.centroid_W.z() > 2.5) run.hole.push_back(c);
  return run;
}

TEST(ViewPoint, CentroidCellUnderACeilingHoleIsTooCloseToTheCeiling) {
  // Without the clearance (the rule before): the view points sit at the ceiling
  // and Alg. 2's segment check refuses them: no D, a dead end.
  std::vector<octomap::OcTreeKey> occ;
  const Flight run = fly(0.0, &occ);
  ASSERT_EQ(run.hole.size(), 2u);
  for (const auto& c : run.hole) {
    EXPECT_NEAR(c.cluster.view_point_W.z(), 2.9, 1e-6);
    EXPECT_LT(clearanceOf(c.cluster.view_point_W, occ), 1.1);
    EXPECT_FALSE(c.direct);
  }
  EXPECT_EQ(run.r.num_direct, 0u);
  EXPECT_EQ(run.r.kind, GoalKind::Reposition);
}

TEST(ViewPoint, ViewPointGetsTheVehicleClearanceAndTheClusterIsDirect) {
  std::vector<octomap::OcTreeKey> occ;
  const Flight before = fly(0.0);
  const Flight run = fly(1.0, &occ);
  ASSERT_EQ(run.hole.size(), 2u);
  ASSERT_EQ(before.hole.size(), 2u);
  mapping::Mapper m;
  buildMap(m);
  for (std::size_t i = 0; i < run.hole.size(); ++i) {
    const Eigen::Vector3d v = run.hole[i].cluster.view_point_W;
    // No occupied cell centre within clearance + half a cell (the D*+ layer's rule).
    EXPECT_GE(clearanceOf(v, occ), 1.1 - 1e-9) << v.transpose();
    // A known free cell, moved at most max_shift (1 m, one cell a step) from the old one.
    const octomap::OcTreeNode* n = m.tree().search(v.x(), v.y(), v.z());
    ASSERT_NE(n, nullptr);
    EXPECT_FALSE(m.tree().isNodeOccupied(n));
    EXPECT_LE((v - before.hole[i].cluster.view_point_W).cwiseAbs().maxCoeff(), 1.0 + 1e-9);
    // The cluster keeps its cells and centroid: only where the vehicle goes changed.
    EXPECT_EQ(run.hole[i].cluster.num_cells, before.hole[i].cluster.num_cells);
    EXPECT_EQ(run.hole[i].cluster.centroid_W, before.hole[i].cluster.centroid_W);
    // Straight ahead and now reachable in a straight line: directly accessible.
    EXPECT_TRUE(run.hole[i].direct) << v.transpose();
  }
  ASSERT_EQ(run.r.kind, GoalKind::Direct);
  EXPECT_GT(run.r.goal_W.x(), 3.9);
  EXPECT_LT(run.r.goal_W.x(), 6.1);
}

TEST(ViewPoint, OpenSpaceViewPointIsUnchanged) {
  // Far from every wall the centroid cell already has the clearance.
  mapping::Mapper m;
  std::vector<octomap::OcTreeKey> free;
  addBox(free, CellBox{0, 49, -15, 15, -15, 15});  // 10 x 6 x 6 m of free space, no wall
  m.insertCells(free, {});
  Explorer off(config(0.0)), on(config(1.0));
  const Eigen::Vector3d p(1.1, 0.1, 0.1);
  const auto a = off.update(m, p, Eigen::Vector3d::UnitX(), 0.0);
  const auto b = on.update(m, p, Eigen::Vector3d::UnitX(), 0.0);
  ASSERT_EQ(a.num_clusters, b.num_clusters);
  const auto ca = off.store().clusters(), cb = on.store().clusters();
  for (std::size_t i = 0; i < ca.size(); ++i) EXPECT_EQ(ca[i].view_point_W, cb[i].view_point_W);
}

TEST(ViewPoint, BadClearanceConfigNamesTheField) {
  Explorer::Config c;
  c.view_point_clearance_m = -1.0;
  try {
    Explorer e(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("view_point_clearance_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mcq::explorer
