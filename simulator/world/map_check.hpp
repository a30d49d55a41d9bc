#pragma once
// A flight's map (OctoMap .bt) checked against the world it was flown in: the
// map's free space that is rock by the analytic model, deeper than depth_m
// from any triangle. Free space mapped inside the rock is what leaked lidar
// rays leave behind (docs/world.md). YAML worlds only.
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "world/world.hpp"

namespace mcq::world {

struct MapCheck {
  std::size_t free_voxels{0};     // free leaves, counted in cells of the map's resolution
  std::size_t free_in_rock{0};    // of those, centre in the rock deeper than depth_m from the mesh
  double deepest_m{0.0};          // the deepest such cell's distance from the mesh (capped at 20 m)
  Eigen::Vector3d deepest_W{Eigen::Vector3d::Zero()};
};

// Throws WorldError for a mesh world or an unreadable map.
MapCheck checkMap(const World& world, const std::string& map_bt, double depth_m = 0.5);

}  // namespace mcq::world
