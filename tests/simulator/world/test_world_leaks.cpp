// Watertightness of the generated worlds: no ray from the air gets out
// through the mesh into the rock (leak_finder.hpp says what a leak is), by
// random rays, rays around every junction and rays aimed at the seams where
// two, three or four walls meet; and the finder itself finds a punched hole.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "world/leak_finder.hpp"
#include "world/world.hpp"

using namespace mcq::world;

namespace {

const std::string kWorlds = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/";

const World& world(const std::string& name) {
  static std::map<std::string, World> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, World::fromYaml(kWorlds + name + ".yaml")).first;
  return it->second;
}

// The first few leaks, for the failure message.
std::string describe(const LeakReport& r) {
  std::string s = r.label + ": " + std::to_string(r.leaks.size()) + " of " + std::to_string(r.rays) + " rays leak";
  for (std::size_t i = 0; i < r.leaks.size() && i < 5; ++i) s += "\n  " + formatLeak(r.leaks[i]);
  return s;
}

// The mesh without the triangles whose centroid is within radius_m of c.
TriangleMesh punchHole(const TriangleMesh& mesh, const Eigen::Vector3d& c, double radius_m) {
  TriangleMesh out;
  out.vertices = mesh.vertices;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d g = (mesh.vertices[static_cast<std::size_t>(t[0])] + mesh.vertices[static_cast<std::size_t>(t[1])] +
                               mesh.vertices[static_cast<std::size_t>(t[2])])
                                  .cast<double>() / 3.0;
    if ((g - c).norm() > radius_m) out.triangles.push_back(t);
  }
  return out;
}

}  // namespace

TEST(WorldLeaks, RandomRaysDoNotLeak) {
  // With seams cut 1 mm inside the other piece's air and straight across
  // corners, these settings found 1 leak in the lava tube
  // (0 in two-branch); with 8000 origins x 500 rays, 29 and 20 of 4.0 M.
  for (const std::string name : {"lava-tube", "two-branch", "loop", "descent"}) {
    LeakProbe p;
    p.origins = 400;
    p.rays_each = 250;
    p.label = name;
    const LeakReport r = findLeaks(world(name), p);
    ASSERT_EQ(r.rays, 100000);
    EXPECT_EQ(r.leaks.size(), 0u) << describe(r);
  }
}

TEST(WorldLeaks, RaysAroundEveryJunctionDoNotLeak) {
  // Origins within the node's largest radius + 2 m of each junction, bend and
  // the skylight.
  for (const std::string name : {"lava-tube", "two-branch", "long-tube", "loop", "descent"}) {
    LeakProbe base;
    base.origins = 100;
    base.rays_each = 200;
    const auto probes = junctionProbes(world(name), base);
    EXPECT_GE(probes.size(), 2u) << name;
    for (const LeakProbe& p : probes) {
      const LeakReport r = findLeaks(world(name), p);
      EXPECT_EQ(r.leaks.size(), 0u) << name << " " << describe(r);
    }
  }
}

TEST(WorldLeaks, RaysAtTwoWallSeamsDoNotLeak) {
  // Where one piece's triangles sagged past another's 1 mm cut: with such a
  // cut, 158 of these 60,000 rays leaked at straight's shaft seam and 22
  // in two-branch (0 in long-tube and the lava tube).
  for (const std::string name : {"straight", "long-tube", "two-branch", "lava-tube", "loop", "descent"}) {
    SeamProbe p;
    p.targets = 3000;
    p.rays_each = 20;
    const LeakReport r = findSeamLeaks(world(name), p);
    ASSERT_GT(r.rays, 50000) << name;
    EXPECT_EQ(r.leaks.size(), 0u) << name << " " << describe(r);
  }
}

TEST(WorldLeaks, RaysWhereThreeOrFourWallsMeetDoNotLeak) {
  // With a cut straight across the corner where two covers meet,
  // 134 of these 60,000 rays leaked in two-branch (at j1), 203 in the
  // lava tube (at j1 and the four-way j2).
  for (const std::string name : {"two-branch", "lava-tube", "loop", "descent"}) {
    SeamProbe p;
    p.targets = 3000;
    p.rays_each = 20;
    p.min_walls = 3;
    p.band_m = 0.1;
    const LeakReport r = findSeamLeaks(world(name), p);
    ASSERT_GT(r.rays, 55000) << name;
    EXPECT_EQ(r.leaks.size(), 0u) << name << " " << describe(r);
  }
}

TEST(WorldLeaks, FinderFindsAPunchedHole) {
  // straight.yaml: a smooth 3 m tube along x from the skylight (x = 0) to a
  // dead end (x = 40). A 0.25 m hole in its roof at x = 15 and one in the
  // shaft's seam must be found, named and located.
  const World& w = world("straight");
  const CaveModel& model = *w.caveModel();
  const Eigen::Vector3d roof(15.0, 0.0, 3.0);
  const World holed = World::fromTriangles(punchHole(w.mesh(), roof, 0.25), w.startPosition(), 0.0);
  LeakProbe p;
  p.centre_W = Eigen::Vector3d(15.0, 0.0, 0.0);
  p.radius_m = 1.5;
  p.origins = 100;
  p.rays_each = 500;
  EXPECT_EQ(findLeaks(w, model, p).leaks.size(), 0u);
  const LeakReport r = findLeaks(holed, model, p);
  ASSERT_GE(r.leaks.size(), 10u);
  for (const Leak& l : r.leaks) {
    EXPECT_LT((l.exit_W - roof).norm(), 0.4) << formatLeak(l);
    ASSERT_FALSE(l.surfaces.empty());
    EXPECT_EQ(l.surfaces.front().piece, "skylight-end");
    EXPECT_EQ(l.near_node.substr(0, 9), "skylight ") << l.near_node;
  }
  // The shaft (radius 2.1 m) meets the roof above the axis at x = 2.1 m.
  const Eigen::Vector3d seam(2.1, 0.0, 3.0);
  const World seam_holed = World::fromTriangles(punchHole(w.mesh(), seam, 0.15), w.startPosition(), 0.0);
  SeamProbe s;
  s.targets = 3000;
  const LeakReport rs = findSeamLeaks(seam_holed, model, s);
  ASSERT_GE(rs.leaks.size(), 5u);
  // Each passes through the hole (its exit may be further on, where a ray that
  // grazes the shaft's wall last leaves the air).
  for (const Leak& l : rs.leaks) {
    const double t = std::clamp((seam - l.origin_W).dot(l.dir_W), 0.0, l.t_exit_m);
    EXPECT_LT((l.origin_W + t * l.dir_W - seam).norm(), 0.4) << formatLeak(l);
  }
}

TEST(WorldLeaks, RejectsMeshWorldsAndBadProbes) {
  const World& w = world("straight");
  const World mesh = World::fromTriangles(w.mesh(), w.startPosition(), 0.0);
  EXPECT_THROW(findLeaks(mesh, LeakProbe{}), WorldError);
  EXPECT_THROW(findSeamLeaks(mesh, SeamProbe{}), WorldError);
  LeakProbe bad;
  bad.origins = 0;
  EXPECT_THROW(findLeaks(w, bad), WorldError);
  bad = LeakProbe{};
  bad.step_m = 0.0;
  EXPECT_THROW(findLeaks(w, bad), WorldError);
  SeamProbe three;
  three.min_walls = 3;  // one tube and the shaft: two walls at most
  EXPECT_THROW(findSeamLeaks(w, three), WorldError);
  LeakProbe rock;  // a ball in the rock: no free origin
  rock.centre_W = Eigen::Vector3d(20.0, 0.0, -8.0);
  rock.radius_m = 1.0;
  EXPECT_THROW(findLeaks(w, rock), WorldError);
}
