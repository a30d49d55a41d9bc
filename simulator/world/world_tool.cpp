// mcq_world_tool: loads a world YAML, prints its size, and optionally writes
// the mesh (OBJ) and the ground-truth OctoMap (.bt); --probe answers the
// simulator's own queries at a point (free, clearance, floor below), which is
// how a collision event in a run is checked against the world. --leaks,
// --junction-leaks and --seam-leaks cast rays from the air and report the ones
// that get out through the mesh (leak_finder.hpp): where, and which pieces
// meet there. --check-map counts a flight map's free cells inside the rock.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "tool/cli.hpp"
#include "tool/exit_codes.hpp"

#include "world/leak_finder.hpp"
#include "world/map_check.hpp"
#include "world/mesh_io.hpp"
#include "world/truth_export.hpp"
#include "world/world.hpp"

namespace {

// Each probe's count and its first 'list' leaks, then the total by the group
// of pieces whose surfaces pass within 0.1 m of the exit.
void printLeaks(const std::vector<mcq::world::LeakReport>& reports, int list) {
  if (reports.empty()) return;
  long rays = 0, leaks = 0;
  std::map<std::string, int> by_pieces;
  for (const auto& r : reports) {
    rays += r.rays;
    leaks += static_cast<long>(r.leaks.size());
    std::printf("leaks %-10s %ld of %ld rays (%.2f per 100k)\n", r.label.c_str(), static_cast<long>(r.leaks.size()),
                r.rays, r.ratePer100k());
    for (std::size_t i = 0; i < r.leaks.size(); ++i) {
      const auto& l = r.leaks[i];
      std::vector<std::string> names;
      for (const auto& s : l.surfaces)
        if (std::abs(s.field_m) < 0.1) names.push_back(s.piece);
      std::sort(names.begin(), names.end());
      std::string key;
      for (const auto& n : names) key += (key.empty() ? "" : " + ") + n;
      ++by_pieces[key.empty() ? "(no surface within 0.1 m)" : key];
      if (static_cast<int>(i) < list) std::printf("  %s\n", mcq::world::formatLeak(l).c_str());
    }
  }
  std::printf("leaks total %ld of %ld rays (%.2f per 100k)\n", leaks, rays,
              rays > 0 ? 1e5 * static_cast<double>(leaks) / static_cast<double>(rays) : 0.0);
  for (const auto& [k, n] : by_pieces) std::printf("  %4d at %s\n", n, k.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"MCQ world tool: mesh and truth export of a world file"};
  std::string world_path, obj_path, bt_path;
  double res_m = 0.2;
  app.add_option("world", world_path, "world YAML file")->required();
  app.add_option("--obj", obj_path, "write the mesh as OBJ");
  app.add_option("--bt", bt_path, "write the truth OctoMap (.bt)");
  app.add_option("--res", res_m, "truth resolution, metres");
  std::vector<std::vector<double>> probes;
  app.add_option("--probe", probes, "print free / clearance / floor below at X Y Z (repeatable)")
      ->expected(3)
      ->allow_extra_args(false);
  int leak_origins = 0, junction_origins = 0, leak_rays = 500, leak_list = 20;
  std::uint64_t leak_seed = 7;
  double leak_depth = 0.5;
  app.add_option("--leaks", leak_origins, "leak finder: this many ray origins over the whole world");
  app.add_option("--junction-leaks", junction_origins,
                 "leak finder: this many ray origins around each junction, bend and the skylight");
  app.add_option("--rays", leak_rays, "leak finder: rays from each origin");
  app.add_option("--seed", leak_seed, "leak finder: random seed");
  app.add_option("--depth", leak_depth, "leak finder: rock this far from any triangle is a leak, metres");
  int seam_targets = 0, seam_rays = 20, seam_walls = 2;
  double seam_band = 0.05;
  app.add_option("--seam-leaks", seam_targets, "leak finder: this many targets on the seams where walls meet");
  app.add_option("--seam-rays", seam_rays, "leak finder: rays aimed at each seam target");
  app.add_option("--seam-walls", seam_walls, "leak finder: seam targets where at least this many walls meet");
  app.add_option("--seam-band", seam_band, "leak finder: walls within this of a target meet there, metres");
  std::string check_map;
  app.add_option("--check-map", check_map,
                 "count a flight map's (.bt) free cells that are rock deeper than --depth from the mesh");
  app.add_option("--list", leak_list, "leak finder: print at most this many leaks per probe");
  mcq::tool::addVersionFlag(app, "mcq_world_tool");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;
  try {
    const auto world = mcq::world::World::fromYaml(world_path);
    const auto& b = world.bounds();
    std::printf("world '%s': %zu vertices, %zu triangles, bounds [%.1f %.1f %.1f]..[%.1f %.1f %.1f]\n",
                world.name().c_str(), world.mesh().vertices.size(), world.mesh().triangles.size(), b.min().x(),
                b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z());
    for (const auto& xyz : probes) {
      const Eigen::Vector3d p(xyz.at(0), xyz.at(1), xyz.at(2));
      if (!p.allFinite()) throw std::runtime_error("--probe: the point must be finite");
      const auto floor = world.floorHeightBelow(p);
      std::printf("probe (%.3f, %.3f, %.3f): %s, clearance %.3f m, floor below %s\n", p.x(), p.y(), p.z(),
                  world.isFree(p) ? "free" : "NOT free", world.distanceToSurface(p),
                  floor ? std::to_string(*floor).c_str() : "none");
    }
    std::vector<mcq::world::LeakProbe> leak_probes;
    mcq::world::LeakProbe base;
    base.rays_each = leak_rays;
    base.seed = leak_seed;
    base.depth_m = leak_depth;
    if (leak_origins > 0) {
      base.origins = leak_origins;
      base.label = "bounds";
      leak_probes.push_back(base);
    }
    if (junction_origins > 0) {
      base.origins = junction_origins;
      for (const auto& p : mcq::world::junctionProbes(world, base)) leak_probes.push_back(p);
    }
    std::vector<mcq::world::LeakReport> reports;
    for (const auto& probe : leak_probes) reports.push_back(mcq::world::findLeaks(world, probe));
    if (seam_targets > 0) {
      mcq::world::SeamProbe sp;
      sp.targets = seam_targets;
      sp.rays_each = seam_rays;
      sp.min_walls = seam_walls;
      sp.band_m = seam_band;
      sp.seed = leak_seed;
      sp.depth_m = leak_depth;
      reports.push_back(mcq::world::findSeamLeaks(world, sp));
    }
    printLeaks(reports, leak_list);
    if (!check_map.empty()) {
      const auto c = mcq::world::checkMap(world, check_map, leak_depth);
      std::printf("map %s: %zu free cells, %zu in the rock deeper than %.2f m from the mesh", check_map.c_str(),
                  c.free_voxels, c.free_in_rock, leak_depth);
      if (c.free_in_rock > 0)
        std::printf(" (deepest %.2f m at %.2f %.2f %.2f)", c.deepest_m, c.deepest_W.x(), c.deepest_W.y(),
                    c.deepest_W.z());
      std::printf("\n");
    }
    if (!obj_path.empty()) mcq::world::saveObj(world.mesh(), obj_path);
    if (!bt_path.empty()) {
      const auto s = mcq::world::exportTruth(world, res_m, bt_path);
      std::printf("truth at %.2f m: free %.1f m^3 (%zu voxels), occupied %.1f m^3 (%zu voxels)\n", res_m,
                  s.free_volume_m3, s.free_voxels, s.occupied_volume_m3, s.occupied_voxels);
    }
  } catch (const std::exception& e) {
    // A world file that does not load is the usual cause; every failure
    // here is about the input named on the command line.
    std::fprintf(stderr, "error: %s\n", e.what());
    return mcq::tool::kExitBadInput;
  }
  return mcq::tool::kExitOk;
}
