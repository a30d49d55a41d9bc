#pragma once
// Finds where rays from a generated world's air get out through its mesh.
// A ray "leaks" when, before its first mesh hit (or within max_range_m if it
// hits nothing), it passes a point that is rock by the analytic model (not
// free and below the shaft's open top) more than depth_m from any triangle.
// A leaked lidar ray maps free space inside the rock (docs/world.md). Each leak says where the ray left the air and which pieces' surfaces
// pass there, so a hole in the mesh can be traced to the seam that made it.
// YAML worlds only: it needs the analytic model (World::caveModel()).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "world/world.hpp"

namespace mcq::world {

struct LeakProbe {
  // Origins uniformly in the ball (centre_W, radius_m); radius_m <= 0 means
  // uniformly in the whole world's bounds.
  Eigen::Vector3d centre_W{Eigen::Vector3d::Zero()};
  double radius_m{0.0};
  int origins{1000};             // free origins used (drawn until this many qualify)
  int rays_each{500};            // uniformly random directions from each
  double min_clearance_m{1.0};   // origins at least this far from the mesh
  double max_range_m{60.0};
  double depth_m{0.5};           // rock this far from any triangle counts as a leak
  double step_m{0.2};            // sampling step along each ray
  std::uint64_t seed{7};
  std::string label;             // names the probe in reports ("j2", "bounds")
};

// A surface passing near a point: a tube ("j1-j2"), "shaft" or a boulder
// ("boulder 12"), with its field there (about the signed distance, < 0 in its air).
struct SurfaceNear {
  std::string piece;
  double field_m{0.0};
};

struct Leak {
  Eigen::Vector3d origin_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d dir_W{Eigen::Vector3d::UnitX()};
  double t_exit_m{0.0};     // where the ray leaves the air (analytic wall, bisected to 1 mm)
  Eigen::Vector3d exit_W{Eigen::Vector3d::Zero()};
  double gap_m{0.0};        // distance from exit_W to the nearest triangle
  double t_hit_m{0.0};      // its first mesh hit (max_range_m if none)
  std::vector<SurfaceNear> surfaces;  // within 0.3 m of exit_W, nearest first
  std::string near_node;    // closest node id and its distance, "j2 (4.1 m)"
};

struct LeakReport {
  std::string label;
  long rays{0};
  std::vector<Leak> leaks;
  double ratePer100k() const { return rays > 0 ? 1e5 * static_cast<double>(leaks.size()) / static_cast<double>(rays) : 0.0; }
};

// Rays aimed at the seams, far denser there than random rays. Targets are
// points on a tube's wall (cylinder or dome) that lie on the air's boundary
// (inside no other piece's air by more than 2 cm, in no boulder) within band_m
// of the walls of at least min_walls - 1 other pieces (tubes, the shaft); each
// gets rays_each rays from free points 1-4 m away on its air side, aimed at the
// target plus a random offset of up to jitter_m.
struct SeamProbe {
  int targets{2000};
  int rays_each{20};
  int min_walls{2};      // 3: only near points where three or more walls meet
  double band_m{0.05};
  double jitter_m{0.03};
  double depth_m{0.5};
  double step_m{0.2};
  double max_range_m{60.0};
  std::uint64_t seed{11};
};

// Throws WorldError for a mesh world, a bad probe, or no target after
// 20,000,000 draws.
LeakReport findSeamLeaks(const World& world, const SeamProbe& probe);
LeakReport findSeamLeaks(const World& mesh_world, const CaveModel& model, const SeamProbe& probe);

// Throws WorldError for a mesh world or a bad probe (counts <= 0, steps <= 0,
// a ball with no qualifying origin after 10,000 draws per origin).
LeakReport findLeaks(const World& world, const LeakProbe& probe);
// The same with the mesh of 'mesh_world' (any World) judged against 'model'
// (how a test checks the finder on a mesh with a hole punched in it).
LeakReport findLeaks(const World& mesh_world, const CaveModel& model, const LeakProbe& probe);

// One probe per node where two or more tubes meet, or where the shaft meets
// its tube (the skylight): origins in a ball of the node's largest tube radius
// + 2 m, the other settings from 'base'. The label is the node id.
std::vector<LeakProbe> junctionProbes(const World& world, const LeakProbe& base);

// The surfaces within tol_m of p (by their fields), nearest first.
std::vector<SurfaceNear> surfacesNear(const CaveModel& model, const Eigen::Vector3d& p_W, double tol_m);

// One line per leak: exit point, gap, pieces, node.
std::string formatLeak(const Leak& leak);

}  // namespace mcq::world
