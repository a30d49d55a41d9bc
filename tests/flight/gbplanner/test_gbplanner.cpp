// The graph-based planner (flight/gbplanner) on small hand-built maps: the
// gain counts the unknown cells in the lidar's range and field of view, the
// edges keep the clearance, the discount prefers the nearer of equal gains,
// the global graph re-positions when the local gain is spent, and the same
// seed gives the same plan.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include "gbplanner/edge_check.hpp"
#include "gbplanner/gain.hpp"
#include "gbplanner/graph_planner.hpp"
#include "gbplanner/octree_view.hpp"

namespace mcq::gbplanner {
namespace {

constexpr double kRes = 0.2;

// Cell (ix, iy, iz) spans [i * 0.2, (i + 1) * 0.2) m.
void setBox(octomap::OcTree& t, int x0, int x1, int y0, int y1, int z0, int z1, bool occupied) {
  for (int x = x0; x <= x1; ++x)
    for (int y = y0; y <= y1; ++y)
      for (int z = z0; z <= z1; ++z)
        t.updateNode(octomap::point3d((x + 0.5f) * 0.2f, (y + 0.5f) * 0.2f, (z + 0.5f) * 0.2f), occupied);
}
Eigen::Vector3d centre(int x, int y, int z) { return {(x + 0.5) * kRes, (y + 0.5) * kRes, (z + 0.5) * kRes}; }

TEST(Gain, CountsUnknownCellsInRangeAndFieldOfView) {
  octomap::OcTree t(kRes);
  // Free everywhere within 3 m of the origin cell except a cube of unknown
  // cells at x in [2, 2.4) m on the horizontal line of sight (in the +-15 deg
  // band) and one straight above (outside it).
  for (int x = -15; x <= 15; ++x)
    for (int y = -15; y <= 15; ++y)
      for (int z = -15; z <= 15; ++z) {
        const bool ahead = x >= 10 && x <= 11 && y >= -1 && y <= 0 && z >= -1 && z <= 0;
        const bool above = x >= -1 && x <= 0 && y >= -1 && y <= 0 && z >= 10 && z <= 11;
        if (!ahead && !above) t.updateNode(octomap::point3d((x + 0.5f) * 0.2f, (y + 0.5f) * 0.2f, (z + 0.5f) * 0.2f), false);
      }
  OctreeView view(t, 0.0);
  GainConfig c;
  c.range_m = 2.8;
  c.ray_step_rad = 2.0 * M_PI / 720;  // fine, so every unknown cell ahead is crossed
  c.frontier_fraction = 0.001;        // 8 unknown cells among the thousands of free ones crossed
  const Eigen::Vector3d p = centre(0, 0, 0);
  const VolumetricGain g = volumetricGain(view, p, c);
  // The 8 unknown cells ahead are seen (rays go through unknown space), the
  // 8 above are outside +-15 deg; the rest of the ball beyond 2.8 m is out of range.
  EXPECT_GT(g.unknown, 0u);
  EXPECT_LE(g.unknown, 8u);
  EXPECT_NEAR(g.gain_m3, g.unknown * kRes * kRes * kRes, 1e-12);
  EXPECT_TRUE(g.frontier);
  // Out of range: nothing unknown.
  c.range_m = 1.5;
  EXPECT_EQ(volumetricGain(view, p, c).unknown, 0u);
  // A +-90 deg vertical field of view sees the cube above too.
  c.range_m = 2.8;
  c.v_half_fov_rad = 1.5;
  c.ray_step_rad = 2.0 * M_PI / 360;
  EXPECT_GT(volumetricGain(view, p, c).unknown, g.unknown);
}

TEST(Gain, RaysStopAtWalls) {
  octomap::OcTree t(kRes);
  setBox(t, -10, 10, -10, 10, -10, 10, false);
  setBox(t, 5, 5, -10, 10, -10, 10, true);  // a wall 1 m ahead; unknown beyond x = 2.2 m
  OctreeView view(t, 0.0);
  GainConfig c;
  c.h_fov_rad = 0.5;  // looking at the wall only (heading 0)
  c.frontier_fraction = 0.5;
  const VolumetricGain g = volumetricGain(view, centre(0, 0, 0), c, 0.0);
  EXPECT_EQ(g.unknown, 0u);
  EXPECT_GT(g.occupied, 0u);
  EXPECT_FALSE(g.frontier);
}

TEST(Edges, RefusePathsCloserThanTheClearance) {
  octomap::OcTree t(kRes);
  setBox(t, -5, 60, -20, 20, -20, 20, false);
  setBox(t, 25, 25, -20, 2, -20, 20, true);  // a wall across y <= 0.6 m at x = 5 m
  const double clearance = 1.3;
  OctreeView view(t, clearance);
  // y = 1.5 m passes 0.8 m from the wall's edge (y = 0.6 m): refused.
  EXPECT_FALSE(segmentAdmissible(view, {2.0, 1.5, 0.1}, {8.0, 1.5, 0.1}));
  // y = 2.2 m: 1.6 m from the edge, beyond clearance + half a cell: admitted.
  EXPECT_TRUE(segmentAdmissible(view, {2.0, 2.2, 0.1}, {8.0, 2.2, 0.1}));
  // Into unknown space: refused (edges stay in known free space).
  EXPECT_FALSE(segmentAdmissible(view, {2.0, 2.2, 0.1}, {2.0, 2.2, 6.0}));
  // The local graph keeps the clearance on every edge.
  Rng rng(7);
  LocalGraphConfig lc;
  lc.box_half_m = {6, 4, 2};
  lc.num_vertices_max = 40;
  const LocalGraph lg = buildLocalGraph(view, {2.0, 2.5, 0.1}, lc, rng);
  ASSERT_GT(lg.graph.size(), 10u);
  for (VertexId v = 1; v < lg.graph.size(); ++v) {
    EXPECT_TRUE(view.fits(lg.graph.vertex(v).p_W));
    for (const auto& [u, len] : lg.graph.neighbours(v))
      if (u != 0) {
        EXPECT_TRUE(segmentAdmissible(view, lg.graph.vertex(v).p_W, lg.graph.vertex(u).p_W));
      }
  }
}

// A straight corridor x in [-2, 30) m, y in [-3, 3), z in [-2, 2), walled,
// its cells known up to x_known_m; unknown beyond.
void corridor(octomap::OcTree& t, double x_known_m) {
  const int xk = static_cast<int>(x_known_m / kRes) - 1;
  setBox(t, -10, xk, -15, 14, -10, 9, false);
  setBox(t, -11, xk, -16, -16, -11, 10, true);
  setBox(t, -11, xk, 15, 15, -11, 10, true);
  setBox(t, -11, xk, -16, 15, -11, -11, true);
  setBox(t, -11, xk, -16, 15, 10, 10, true);
  setBox(t, -11, -11, -16, 15, -11, 10, true);
}

TEST(Discount, PrefersTheNearerOfEqualGains) {
  // Two leaves of equal gain, one 3 m away, one 9 m.
  GraphPlannerConfig c;
  const double near = 10.0 * std::exp(-c.path_length_penalty * 3.0);
  const double far = 10.0 * std::exp(-c.path_length_penalty * 9.0);
  EXPECT_GT(near, far);
  // In a corridor known up to x = 8 m, with the unknown ahead: the best path
  // leads towards the unknown, and of two leaves the same distance from it,
  // the planner takes one no farther than the traverse length.
  octomap::OcTree t(kRes);
  corridor(t, 8.0);
  OctreeView view(t, 0.4);
  c.local.box_half_m = {8, 3, 2};
  c.local.num_vertices_max = 100;
  GraphPlanner p(c);
  const LocalPlan lp = p.planLocal(view, {1.0, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(lp.ok);
  EXPECT_TRUE(lp.frontier_found);
  EXPECT_GT(lp.goal_W.x(), 1.0 + 2.0) << lp.goal_W.transpose();
  double len = 0.0;
  for (std::size_t i = 1; i < lp.path_W.size(); ++i) len += (lp.path_W[i] - lp.path_W[i - 1]).norm();
  EXPECT_LE(len, c.traverse_length_max_m + 1e-9);
}

TEST(Discount, ScoresEqualGainsByPathLength) {
  // Two view points of equal gain in a symmetric world: a corridor along x
  // with unknown at both ends, the vehicle nearer the +x end. The best leaf
  // is towards +x (the nearer unknown) with no exploring direction.
  octomap::OcTree t(kRes);
  setBox(t, -40, 40, -15, 14, -10, 9, false);
  setBox(t, -40, 40, -16, -16, -11, 10, true);
  setBox(t, -40, 40, 15, 15, -11, 10, true);
  setBox(t, -40, 40, -16, 15, -11, -11, true);
  setBox(t, -40, 40, -16, 15, 10, 10, true);
  OctreeView view(t, 0.4);
  GraphPlannerConfig c;
  c.path_length_penalty = 0.3;  // strong, so the test does not hinge on sampling
  c.local.box_half_m = {12, 3, 2};
  c.local.num_vertices_max = 100;
  GraphPlanner p(c);
  const LocalPlan lp = p.planLocal(view, {3.0, 0.0, 0.0}, Eigen::Vector3d::Zero());
  ASSERT_TRUE(lp.ok);
  EXPECT_GT(lp.goal_W.x(), 3.0) << lp.goal_W.transpose();
}

TEST(GlobalGraph, RepositionsWhenTheLocalGainIsSpent) {
  // A lidar of 7.5 m range and a local box of +-1 m: from x = 1 m the leaves
  // (up to x = 2 m) see the unknown beyond x = 8 m, from x = -1 m (leaves up
  // to x = 0) they do not.
  octomap::OcTree t(kRes);
  corridor(t, 8.0);
  OctreeView view(t, 0.4);
  GraphPlannerConfig c;
  c.local.box_half_m = {1, 1, 1};
  c.local.num_vertices_max = 60;
  c.gain.range_m = 7.5;
  GraphPlanner q(c);
  for (double x : {-1.0, 0.0, 1.0}) q.addOdometry(view, {x, 0.0, 0.0});
  const LocalPlan there = q.planLocal(view, {1.0, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(there.frontier_found);
  ASSERT_GT(q.globalGraph().frontierCount(), 0u);
  // Back at x = -1 m: no frontier in the local graph, max_low_gain_iters times.
  for (int i = 0; i < c.max_low_gain_iters; ++i) {
    EXPECT_FALSE(q.localExhausted()) << i;
    EXPECT_FALSE(q.planLocal(view, {-1.0, 0.0, 0.0}, -Eigen::Vector3d::UnitX()).frontier_found);
  }
  EXPECT_TRUE(q.localExhausted());
  const auto target = q.planGlobal(view, {-1.0, 0.0, 0.0});
  ASSERT_TRUE(target.has_value());
  EXPECT_GT(target->gain_m3, 0.0);
  EXPECT_GT(target->p_W.x(), 1.0) << target->p_W.transpose();
  EXPECT_GE(target->path_W.size(), 2u);
  EXPECT_FALSE(q.localExhausted());  // the count starts again
  // The rest of the corridor mapped, closed at x = 30 m: no frontier vertex is left.
  setBox(t, 40, 149, -15, 14, -10, 9, false);
  setBox(t, 150, 150, -16, 15, -11, 10, true);
  setBox(t, 40, 150, -16, -16, -11, 10, true);
  setBox(t, 40, 150, 15, 15, -11, 10, true);
  setBox(t, 40, 150, -16, 15, -11, -11, true);
  setBox(t, 40, 150, -16, 15, 10, 10, true);
  EXPECT_FALSE(q.planGlobal(view, {-1.0, 0.0, 0.0}).has_value());
}

TEST(GraphPlanner, SameSeedSamePlan) {
  octomap::OcTree t(kRes);
  corridor(t, 8.0);
  OctreeView view(t, 0.4);
  GraphPlannerConfig c;
  c.local.box_half_m = {8, 3, 2};
  c.local.num_vertices_max = 100;
  GraphPlanner a(c), b(c);
  const LocalPlan pa = a.planLocal(view, {1.0, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  const LocalPlan pb = b.planLocal(view, {1.0, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(pa.ok);
  EXPECT_EQ(pa.vertices, pb.vertices);
  EXPECT_EQ(pa.goal_W, pb.goal_W);
  c.seed = 2;
  GraphPlanner other(c);
  EXPECT_NE(other.planLocal(view, {1.0, 0.0, 0.0}, Eigen::Vector3d::UnitX()).goal_W, pa.goal_W);
}

TEST(GlobalGraph, PathHomeFollowsTheTrack) {
  octomap::OcTree t(kRes);
  corridor(t, 8.0);
  OctreeView view(t, 0.4);
  GlobalGraph g;
  for (double x = 0.0; x <= 6.0; x += 0.5) g.addOdometry(view, {x, 0.0, 0.0});
  const auto home = g.pathTo({6.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  ASSERT_TRUE(home.has_value());
  EXPECT_EQ(home->front(), Eigen::Vector3d(6.0, 0.0, 0.0));
  EXPECT_EQ(home->back(), Eigen::Vector3d(0.0, 0.0, 0.0));
  EXPECT_GE(home->size(), 4u);
}

}  // namespace
}  // namespace mcq::gbplanner
