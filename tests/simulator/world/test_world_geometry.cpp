// Free space, clearance, floor and ray queries against known answers; mesh
// consistency with the analytic model; determinism; mesh file worlds.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "world/mesh_io.hpp"
#include "world/world.hpp"

using namespace mcq::world;

namespace {

const std::string kWorlds = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/";

// straight.yaml: radius 3 m, smooth, from (0,0,0) (skylight) to (40,0,0).
const World& straight() {
  static const World w = World::fromYaml(kWorlds + "straight.yaml");
  return w;
}
const World& twoBranch() {
  static const World w = World::fromYaml(kWorlds + "two-branch.yaml");
  return w;
}

}  // namespace

TEST(WorldGeometry, StraightTubeIsFree) {
  const World& w = straight();
  EXPECT_EQ(w.name(), "straight");
  EXPECT_TRUE(w.isFree({20, 0, 0}));
  EXPECT_TRUE(w.isFree({20, 2.9, 0}));
  EXPECT_TRUE(w.isFree({20, 0, -2.9}));
  EXPECT_FALSE(w.isFree({20, 3.1, 0}));
  EXPECT_FALSE(w.isFree({20, 0, -3.1}));
  // Dome caps: dead end at x = 40 and the skylight end at x = 0.
  EXPECT_TRUE(w.isFree({42.9, 0, 0}));
  EXPECT_FALSE(w.isFree({43.1, 0, 0}));
  EXPECT_TRUE(w.isFree({-2.9, 0, 0}));
  EXPECT_FALSE(w.isFree({-3.1, 0, 0}));
  // The shaft above the skylight (radius 0.7 * 3 = 2.1 m) up to the surface.
  EXPECT_TRUE(w.isFree({0, 0, 10}));
  EXPECT_FALSE(w.isFree({0, 2.3, 10}));
  EXPECT_FALSE(w.isFree({20, 0, 10}));
  EXPECT_TRUE(w.isFree(w.startPosition()));
  EXPECT_TRUE(w.bounds().contains(Eigen::Vector3d(43.0, 2.9, -2.9)));
}

TEST(WorldGeometry, StraightTubeDistanceToSurface) {
  const World& w = straight();
  // Chord error of the 54-gon wall: 3 * (1 - cos(pi/54)) = 5 mm.
  EXPECT_NEAR(w.distanceToSurface({20, 0, 0}), 3.0, 0.01);
  EXPECT_NEAR(w.distanceToSurface({20, 1, 0}), 2.0, 0.01);
  EXPECT_NEAR(w.distanceToSurface({20, 0, -2}), 1.0, 0.01);
  EXPECT_NEAR(w.distanceToSurface({20, 1.2, 1.6}), 1.0, 0.01);
  // Outside the tube the distance is to the wall too (unsigned).
  EXPECT_NEAR(w.distanceToSurface({20, 4.0, 0}), 1.0, 0.01);
  // Capped by max_m.
  EXPECT_NEAR(w.distanceToSurface({20, 0, 0}, 1.5), 1.5, 1e-6);
  EXPECT_FALSE(w.collides({20, 0, 0}, 1.0));
  EXPECT_TRUE(w.collides({20, 2.5, 0}, 1.0));
  EXPECT_TRUE(w.collides({20, 5.0, 0}, 1.0));  // in the rock
}

TEST(WorldGeometry, StraightTubeFloorAndRays) {
  const World& w = straight();
  ASSERT_TRUE(w.floorHeightBelow({20, 0, 0}).has_value());
  EXPECT_NEAR(*w.floorHeightBelow({20, 0, 0}), -3.0, 0.01);
  EXPECT_NEAR(*w.floorHeightBelow({20, 1, 1}), -std::sqrt(8.0), 0.01);
  EXPECT_NEAR(*w.castRay({20, 0, 0}, {0, 0, 1}, 100), 3.0, 0.01);
  EXPECT_NEAR(*w.castRay({20, 0, 0}, {1, 0, 0}, 100), 23.0, 0.01);  // dome at the dead end
  // Straight up the skylight shaft: open to the sky, nothing is hit.
  EXPECT_FALSE(w.castRay({0, 0, 0}, {0, 0, 1}, 1000).has_value());
  EXPECT_FALSE(w.castRay({20, 0, 0}, {1, 0, 0}, 10).has_value());  // beyond max range
}

TEST(WorldGeometry, RoughWallStaysWithinAmplitude) {
  // two-branch: tube skylight->j1 has radius 5 -> 6 over 60.07 m, roughness 0.3.
  const World& w = twoBranch();
  const Eigen::Vector3d a(0, 0, 0), b(60, 0, -3);
  const Eigen::Vector3d axis = (b - a).normalized();
  const Eigen::Vector3d side = axis.cross(Eigen::Vector3d::UnitZ()).normalized();
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 40; ++i) {
    const double s = 10.0 + i;
    const Eigen::Vector3d c = a + s * axis;
    const auto t = w.castRay(c, side, 50);
    ASSERT_TRUE(t.has_value());
    const double r = 5.0 + s / (b - a).norm();
    EXPECT_LT(std::abs(*t - r), 0.3 + 0.02) << "s " << s;
    lo = std::min(lo, *t - r);
    hi = std::max(hi, *t - r);
  }
  EXPECT_GT(hi - lo, 0.1) << "wall should not be smooth";
}

TEST(WorldGeometry, JunctionIsOpen) {
  // From the junction j1 = (60,0,-3), looking down the branch to end_a = (110,30,-5)
  // and to end_b: no wall of the main tube in the way.
  const World& w = twoBranch();
  const Eigen::Vector3d j1(60, 0, -3);
  for (const Eigen::Vector3d& end : {Eigen::Vector3d(110, 30, -5), Eigen::Vector3d(100, -40, -4)}) {
    const Eigen::Vector3d d = (end - j1).normalized();
    const Eigen::Vector3d from = j1 - 3.0 * d;  // inside the main tube
    ASSERT_TRUE(w.isFree(from));
    const auto t = w.castRay(from, d, 200);
    ASSERT_TRUE(t.has_value());
    EXPECT_GT(*t, 0.8 * (end - from).norm()) << "branch towards " << end.transpose() << " is blocked";
  }
}

TEST(WorldGeometry, BouldersRestOnTheFloor) {
  const World& w = twoBranch();
  const CaveModel* m = w.caveModel();
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->boulders().size(), 40u);
  for (const Boulder& b : m->boulders()) {
    EXPECT_FALSE(w.isFree(b.centre_W));
    EXPECT_GE(b.radius_m, 0.3);
    EXPECT_LE(b.radius_m, 1.2);
    // The floor below the boulder's top is the boulder.
    const Eigen::Vector3d above = b.centre_W + Eigen::Vector3d(0, 0, b.radius_m + 0.5);
    if (!w.isFree(above)) continue;  // low ceiling or wall: not testable here
    const auto floor = w.floorHeightBelow(above);
    ASSERT_TRUE(floor.has_value());
    EXPECT_NEAR(*floor, b.centre_W.z() + b.radius_m, 0.05);
    EXPECT_GT((b.centre_W - w.startPosition()).norm(), b.radius_m + 2.0);
  }
}

TEST(WorldGeometry, MeshAgreesWithAnalyticFreeSpace) {
  // The generated mesh, as a mesh world, classified by ray parity, must agree
  // with the analytic model away from the walls.
  const World& w = twoBranch();
  const World mesh_world = World::fromTriangles(w.mesh(), w.startPosition(), 0.0);
  std::mt19937_64 rng(5);
  const auto& b = w.bounds();
  std::uniform_real_distribution<double> ux(b.min().x(), b.max().x()), uy(b.min().y(), b.max().y()),
      uz(b.min().z(), b.max().z());
  int tested = 0, agree = 0, free_count = 0;
  while (tested < 1500) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    if (w.distanceToSurface(p, 1.0) < 0.3) continue;
    ++tested;
    const bool f = w.isFree(p);
    free_count += f;
    agree += f == mesh_world.isFree(p);
  }
  EXPECT_GT(free_count, 50);
  EXPECT_GE(agree, tested - 3) << "agree " << agree << " of " << tested;
}

TEST(WorldGeometry, DeterministicForASeed) {
  const World again = World::fromYaml(kWorlds + "two-branch.yaml");
  const TriangleMesh& m1 = twoBranch().mesh();
  const TriangleMesh& m2 = again.mesh();
  ASSERT_EQ(m1.vertices.size(), m2.vertices.size());
  ASSERT_EQ(m1.triangles.size(), m2.triangles.size());
  for (std::size_t i = 0; i < m1.vertices.size(); i += 97) EXPECT_EQ(m1.vertices[i], m2.vertices[i]);
  WorldSpec other = loadWorldYaml(kWorlds + "two-branch.yaml");
  other.seed = 8;
  const CaveModel m8(other);
  const CaveModel& m7 = *twoBranch().caveModel();
  EXPECT_NE(m7.boulders()[0].centre_W, m8.boulders()[0].centre_W);
  EXPECT_NE(m7.roughness()(Eigen::Vector3d(1, 2, 3)), m8.roughness()(Eigen::Vector3d(1, 2, 3)));
}

TEST(WorldGeometry, LoadsAnObjMeshWorld) {
  // A 2 m cube around the origin, written here.
  const std::string path = std::string(MCQ_BINARY_DIR) + "/world_geometry_cube.obj";
  {
    std::ofstream f(path);
    f << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
         "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n"
         "f 4 1 5\nf 4 5 8\n";
  }
  const TriangleMesh m = loadMesh(path);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  const World w = World::fromMesh(path, {0, 0, 0}, 0.25);
  EXPECT_EQ(w.caveModel(), nullptr);
  EXPECT_DOUBLE_EQ(w.startYaw(), 0.25);
  EXPECT_TRUE(w.isFree({0, 0, 0}));
  EXPECT_TRUE(w.isFree({0.9, -0.9, 0.9}));
  EXPECT_FALSE(w.isFree({1.1, 0, 0}));
  EXPECT_FALSE(w.isFree({0, 0, -3}));
  EXPECT_NEAR(w.distanceToSurface({0, 0, 0}), 1.0, 1e-5);
  EXPECT_NEAR(w.distanceToSurface({0.5, 0.2, 0}), 0.5, 1e-5);
  EXPECT_NEAR(w.distanceToSurface({2, 2, 0}), std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(*w.floorHeightBelow({0.2, 0.3, 0.5}), -1.0, 1e-5);
  // Round trip through saveObj.
  const std::string copy = std::string(MCQ_BINARY_DIR) + "/world_geometry_cube_copy.obj";
  saveObj(m, copy);
  EXPECT_EQ(loadMesh(copy).triangles.size(), 12u);
}
