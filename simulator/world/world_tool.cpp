// mcq_world_tool: loads a world YAML, prints its size, and optionally writes
// the mesh (OBJ) and the ground-truth OctoMap (.bt); --probe answers the
// simulator's own queries at a point (free, clearance, floor below), which is
// how a collision event in a run is checked against the world.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "world/mesh_io.hpp"
#include "world/truth_export.hpp"
#include "world/world.hpp"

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
  CLI11_PARSE(app, argc, argv);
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
    if (!obj_path.empty()) mcq::world::saveObj(world.mesh(), obj_path);
    if (!bt_path.empty()) {
      const auto s = mcq::world::exportTruth(world, res_m, bt_path);
      std::printf("truth at %.2f m: free %.1f m^3 (%zu voxels), occupied %.1f m^3 (%zu voxels)\n", res_m,
                  s.free_volume_m3, s.free_voxels, s.occupied_volume_m3, s.occupied_voxels);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
