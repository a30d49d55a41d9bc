// Ground-truth export: volumes against analytic values, and the .bt content.
#include <cmath>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "world/map_check.hpp"
#include "world/truth_export.hpp"

using namespace mcq::world;

namespace {

// One smooth straight tube with the skylight at (0,0,0), radius r, length L along x.
WorldSpec straightSpec(double r, double L) {
  WorldSpec s;
  s.name = "straight-test";
  s.seed = 1;
  s.nodes = {{"sky", {0, 0, 0}}, {"end", {L, 0, 0}}};
  s.tubes = {{"sky", "end", r, r}};
  s.skylight = "sky";
  s.start_pos_W = {1, 0, 0};
  return s;
}

// Air volume of a straight tube + its skylight shaft, by 2-D quadrature
// (independent of the voxel code): capsule pi r^2 L + 4/3 pi r^3, plus the
// shaft column from z = 0 to z_top over its disc, minus the capsule's part
// above z = 0 under that disc (counted twice otherwise).
double expectedVolume(double r, double L, double rs, double z_top) {
  const double capsule = M_PI * r * r * L + 4.0 / 3.0 * M_PI * r * r * r;
  double overlap = 0.0;
  const int n = 2000;
  const double h = 2.0 * rs / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -rs + (i + 0.5) * h, y = -rs + (j + 0.5) * h;
      if (x * x + y * y >= rs * rs) continue;
      const double q = x >= 0.0 ? r * r - y * y : r * r - x * x - y * y;  // cylinder / dome
      overlap += std::sqrt(std::max(0.0, q)) * h * h;
    }
  return capsule + M_PI * rs * rs * z_top - overlap;
}

}  // namespace

TEST(WorldTruth, StraightTubeVolumeMatchesAnalytic) {
  for (const auto& [r, L] : {std::pair{3.0, 40.0}, std::pair{2.0, 25.0}}) {
    const World w = World::fromSpec(straightSpec(r, L));
    const Shaft& sh = w.caveModel()->shaft();
    const double expected = expectedVolume(r, L, sh.radius_m, sh.z_top_m);
    const TruthStats s = computeTruth(w, 0.2);
    EXPECT_NEAR(s.free_volume_m3, expected, 0.02 * expected) << "r " << r << " L " << L;
    EXPECT_DOUBLE_EQ(s.free_volume_m3, s.free_voxels * 0.008);
    // The wall shell is about one voxel thick over the wall area.
    const double area = 2 * M_PI * r * L + 4 * M_PI * r * r;
    EXPECT_GT(s.occupied_volume_m3, 0.5 * area * 0.2);
    EXPECT_LT(s.occupied_volume_m3, 2.0 * area * 0.2);
    // The pi r^2 L statement: the tube body dominates.
    EXPECT_NEAR(M_PI * r * r * L / s.free_volume_m3, 1.0, 0.3);
  }
}

TEST(WorldTruth, CoarserResolutionAgrees) {
  const World w = World::fromSpec(straightSpec(3.0, 40.0));
  const double fine = computeTruth(w, 0.2).free_volume_m3;
  const double coarse = computeTruth(w, 0.4).free_volume_m3;
  EXPECT_NEAR(coarse, fine, 0.05 * fine);
}

TEST(WorldTruth, WritesOctomapWithFreeWallAndUnknown) {
  const World w = World::fromSpec(straightSpec(3.0, 40.0));
  const std::string path = std::string(MCQ_BINARY_DIR) + "/world_truth_straight.bt";
  const TruthStats s = exportTruth(w, 0.2, path);
  EXPECT_GT(s.free_voxels, 0u);
  octomap::OcTree tree(path);
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.2);
  const auto occupied = [&](double x, double y, double z) {
    const octomap::OcTreeNode* n = tree.search(x, y, z);
    return n == nullptr ? -1 : (tree.isNodeOccupied(n) ? 1 : 0);
  };
  EXPECT_EQ(occupied(20, 0, 0), 0);       // air
  EXPECT_EQ(occupied(20, 2.7, 0), 0);
  EXPECT_EQ(occupied(20, 3.1, 0), 1);     // wall shell
  EXPECT_EQ(occupied(20, 0, -3.1), 1);
  EXPECT_EQ(occupied(20, 4.5, 0), -1);    // rock: unknown
  EXPECT_EQ(occupied(0, 0, 10), 0);       // shaft air
  // Walking out of the shaft (radius 2.1 m) along +y: air, one wall voxel, rock.
  double y_wall = -1.0;
  for (double y = 0.1; y < 4.0; y += 0.2) {
    if (occupied(0, y, 10) == 0) continue;
    EXPECT_EQ(occupied(0, y, 10), 1) << y;
    EXPECT_EQ(occupied(0, y + 0.2, 10), -1) << y;
    y_wall = y;
    break;
  }
  EXPECT_NEAR(y_wall, 2.1, 0.21);
  const double z_top = w.caveModel()->shaft().z_top_m;
  EXPECT_EQ(occupied(0, 0, z_top + 0.3), -1);  // the sky is not a wall
  // Counting the leaves of the file reproduces the stats.
  double free_v = 0.0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (!tree.isNodeOccupied(*it)) free_v += std::pow(it.getSize(), 3);
  EXPECT_NEAR(free_v, s.free_volume_m3, 1e-6 * s.free_volume_m3);
}

TEST(WorldTruth, MeshWorldByRayParity) {
  // A closed 2 m cube (12 triangles) as a mesh world: free space by ray parity
  // along voxel rows. Voxel centres at +-0.1 .. +-0.9: exactly 10^3 free voxels;
  // rows through the faces' diagonal edges must count one crossing (ROBUST).
  TriangleMesh cube;
  cube.vertices = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
  cube.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                    {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  const World w = World::fromTriangles(cube, {0, 0, 0}, 0.0);
  const TruthStats s = computeTruth(w, 0.2);
  EXPECT_EQ(s.free_voxels, 1000u);
  EXPECT_NEAR(s.free_volume_m3, 8.0, 1e-9);
  EXPECT_EQ(s.occupied_voxels, 6u * 100u);  // one shell voxel outside each face cell
}

TEST(WorldTruth, GeneratedMeshIsClosedForRayParity) {
  // The generated tube + shaft mesh, read as a mesh world, classified by ray
  // parity along voxel rows: only a closed surface (junction seams clipped,
  // no holes or fragments) reproduces the analytic volume.
  const World analytic = World::fromSpec(straightSpec(3.0, 40.0));
  const World mesh = World::fromTriangles(analytic.mesh(), analytic.startPosition(), 0.0);
  const TruthStats a = computeTruth(analytic, 0.2);
  const TruthStats m = computeTruth(mesh, 0.2);
  // The mesh polygon lies inside the circle: slightly less air (~0.3 %).
  EXPECT_NEAR(m.free_volume_m3, a.free_volume_m3, 0.01 * a.free_volume_m3);
}

TEST(WorldTruth, RoughJunctionMeshIsClosedForRayParity) {
  // two-branch: rough walls, a three-way junction, 40 boulders, the shaft.
  // Any hole or stray fragment at a seam would flip whole voxel rows.
  const World analytic = World::fromYaml(std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/two-branch.yaml");
  const World mesh = World::fromTriangles(analytic.mesh(), analytic.startPosition(), 0.0);
  const double a = computeTruth(analytic, 0.2).free_volume_m3;
  const double m = computeTruth(mesh, 0.2).free_volume_m3;
  EXPECT_NEAR(m, a, 0.005 * a);
}

TEST(WorldTruth, BouldersAreNotFree) {
  WorldSpec spec = straightSpec(3.0, 40.0);
  const double plain = computeTruth(World::fromSpec(spec), 0.2).free_volume_m3;
  spec.boulders = 10;
  const World w = World::fromSpec(spec);
  double boulder_air = 0.0;  // boulder volume in the air (~70 % of each)
  for (const Boulder& b : w.caveModel()->boulders()) boulder_air += 4.0 / 3.0 * M_PI * std::pow(b.radius_m, 3);
  const double with = computeTruth(w, 0.2).free_volume_m3;
  EXPECT_LT(with, plain);
  EXPECT_GT(plain - with, 0.4 * boulder_air);
  EXPECT_LT(plain - with, 1.0 * boulder_air);
}

TEST(WorldTruth, RejectsBadResolutionAndPath) {
  const World w = World::fromSpec(straightSpec(3.0, 40.0));
  EXPECT_THROW(computeTruth(w, 0.0), WorldError);
  EXPECT_THROW(computeTruth(w, -1.0), WorldError);
  EXPECT_THROW(exportTruth(w, 0.5, "/nonexistent/dir/x.bt"), WorldError);
}

TEST(WorldTruth, MapCheckCountsFreeCellsInTheRock) {
  // A map of the smooth 3 m straight tube with two free cells in the air, one
  // just outside the wall (0.2 m: the map's own blur, not counted) and one
  // 1.9 m into the rock (what a leaked lidar ray leaves).
  const World w = World::fromSpec(straightSpec(3.0, 40.0));
  octomap::OcTree map(0.2);
  for (const auto& p : {octomap::point3d(20.0f, 0.0f, 0.0f), octomap::point3d(20.0f, 1.0f, 0.0f),
                        octomap::point3d(20.0f, 0.0f, -3.3f), octomap::point3d(20.0f, 0.0f, -5.0f)})
    map.updateNode(p, false);
  map.updateNode(octomap::point3d(20.0f, 0.0f, 2.9f), true);  // occupied: ignored
  const std::string path = std::string(MCQ_BINARY_DIR) + "/world_truth_map_check.bt";
  ASSERT_TRUE(map.writeBinary(path));
  const MapCheck c = checkMap(w, path, 0.5);
  EXPECT_EQ(c.free_voxels, 4u);
  EXPECT_EQ(c.free_in_rock, 1u);
  // The cell's centre (20.1, 0.1, -4.9) is 4.901 m from the axis.
  EXPECT_NEAR(c.deepest_m, std::hypot(0.1, 4.9) - 3.0, 0.01);
  EXPECT_NEAR(c.deepest_W.z(), -4.9, 1e-6);
  EXPECT_THROW(checkMap(w, std::string(MCQ_BINARY_DIR) + "/no-such-map.bt", 0.5), WorldError);
  EXPECT_THROW(checkMap(World::fromTriangles(w.mesh(), w.startPosition(), 0.0), path, 0.5), WorldError);
}
