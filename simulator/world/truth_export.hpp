#pragma once
// Ground-truth occupancy of a world as an OctoMap .bt file: voxels whose centre
// is in the cave air are free; non-free voxels face-adjacent to a free voxel
// are occupied (the wall shell); everything else (rock, sky) is unknown.
#include <cstddef>
#include <string>

#include "world/world.hpp"

namespace mcq::world {

struct TruthStats {
  double resolution_m{0.0};
  std::size_t free_voxels{0};
  std::size_t occupied_voxels{0};
  double free_volume_m3{0.0};      // free_voxels * resolution^3
  double occupied_volume_m3{0.0};  // occupied_voxels * resolution^3
};

// Classifies voxels (OctoMap's grid at resolution_m) and writes out_bt.
// Throws WorldError on a bad resolution or an unwritable file.
TruthStats exportTruth(const World& world, double resolution_m, const std::string& out_bt);
// The same classification without writing a file.
TruthStats computeTruth(const World& world, double resolution_m);

}  // namespace mcq::world
