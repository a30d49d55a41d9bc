#pragma once
// Planning-grid cells: grid distance and the 26-neighbourhood.
// A planning cell is an octree node at the planning depth (see cost_map.hpp);
// its signed index c satisfies centre_W = (c + 0.5) * resolution_m.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <utility>

#include "map_core/keys.hpp"

namespace mcq::planner {

// The cell index and its packing are the map core's (map_core/keys.hpp).
using map_core::CellIndex;
using map_core::packCell;
using map_core::unpackCell;

// Length, in cells, of the shortest 26-connected path between a and b
// (steps of length 1, sqrt 2, sqrt 3): with sorted |d| p >= q >= r it is
// (p - q) + sqrt2 (q - r) + sqrt3 r. It is the exact distance of the unit-cost
// grid, so with every cell costing >= 1 it is an admissible and consistent
// heuristic, and never below the Euclidean distance.
inline double gridDistance(const CellIndex& a, const CellIndex& b) {
  int p = std::abs(a.x - b.x), q = std::abs(a.y - b.y), r = std::abs(a.z - b.z);
  if (p < q) std::swap(p, q);
  if (q < r) std::swap(q, r);
  if (p < q) std::swap(p, q);
  constexpr double kS2 = 1.4142135623730951, kS3 = 1.7320508075688772;
  return (p - q) + kS2 * (q - r) + kS3 * r;
}

struct Neighbour {
  CellIndex d;
  double length_cells;  // 1, sqrt(2) or sqrt(3)
};

// 26-connectivity (edge cost = length * mean cell cost).
inline const std::array<Neighbour, 26>& neighbours26() {
  static const std::array<Neighbour, 26> kN = [] {
    std::array<Neighbour, 26> n{};
    int i = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          n[static_cast<std::size_t>(i++)] = {
              {dx, dy, dz}, std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz))};
        }
    return n;
  }();
  return kN;
}

}  // namespace mcq::planner
