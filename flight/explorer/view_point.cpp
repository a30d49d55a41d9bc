#include "explorer/view_point.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

namespace mcq::explorer {

ViewPointClearance::ViewPointClearance(double clearance_m, double max_shift_m, double resolution_m) {
  if (clearance_m <= 0.0 || resolution_m <= 0.0) return;
  // In half cells, so the radius clearance + res/2 is an integer-comparable value:
  // offset o (cells) is too close when (2|o|)^2 < (2 c / res + 1)^2.
  const double r_half = 2.0 * clearance_m / resolution_m + 1.0;
  r2_ = static_cast<int>(std::ceil(r_half * r_half - 1e-9));
  reach_ = static_cast<int>(std::ceil(r_half / 2.0));
  for (int x = -reach_; x <= reach_; ++x)
    for (int y = -reach_; y <= reach_; ++y)
      for (int z = -reach_; z <= reach_; ++z) {
        const int d2 = 4 * (x * x + y * y + z * z);
        if (d2 < r2_) sphere_.push_back({x, y, z, d2});
      }
  max_steps_ = static_cast<int>(std::floor(max_shift_m / resolution_m + 1e-9));
}

bool ViewPointClearance::find(CellStateReader& reader, const octomap::OcTreeKey& start,
                              octomap::OcTreeKey& out) const {
  if (!enabled()) return false;
  int k[3] = {start[0], start[1], start[2]};
  const auto keyAt = [](int x, int y, int z, octomap::OcTreeKey& key) {
    if (x < 0 || y < 0 || z < 0 || x > 0xFFFF || y > 0xFFFF || z > 0xFFFF) return false;
    key = octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                             static_cast<octomap::key_type>(z));
    return true;
  };
  for (int step = 0; step <= max_steps_; ++step) {
    octomap::OcTreeKey key;
    if (!keyAt(k[0], k[1], k[2], key)) return false;
    const bool free = reader.state(key) == CellState::Free;
    // Fast path: the blocks the sphere reaches hold no occupied cell (sampling
    // the cube's corners, edges and centre finds them all while reach < a block).
    bool blocks_clear = reach_ < static_cast<int>(CellStateReader::kBlockEdge);
    for (int bx = -reach_; bx <= reach_ && blocks_clear; bx += reach_)
      for (int by = -reach_; by <= reach_ && blocks_clear; by += reach_)
        for (int bz = -reach_; bz <= reach_ && blocks_clear; bz += reach_) {
          octomap::OcTreeKey b;
          blocks_clear = keyAt(k[0] + bx, k[1] + by, k[2] + bz, b) && reader.blockClear(b, true);
        }
    if (blocks_clear) {
      if (!free) return false;
      out = key;
      return true;
    }
    // Push away from the occupied cells in the sphere, the nearest weighing most.
    std::int64_t push[3] = {0, 0, 0};
    bool any = false;
    for (const Offset& o : sphere_) {
      octomap::OcTreeKey n;
      if (!keyAt(k[0] + o.dx, k[1] + o.dy, k[2] + o.dz, n)) continue;
      if (reader.state(n) != CellState::Occupied) continue;
      any = true;
      const std::int64_t w = r2_ - o.d2;  // > 0
      push[0] -= w * o.dx;
      push[1] -= w * o.dy;
      push[2] -= w * o.dz;
    }
    if (!any) {
      if (!free) return false;
      out = key;
      return true;
    }
    // One 26-neighbour step along the push: each axis whose share is at least
    // half the largest moves by its sign.
    const std::int64_t m = std::max({std::llabs(push[0]), std::llabs(push[1]), std::llabs(push[2])});
    if (m == 0) return false;  // walls balanced on every side: nowhere better
    for (int a = 0; a < 3; ++a)
      if (2 * std::llabs(push[a]) >= m) k[a] += push[a] > 0 ? 1 : -1;
  }
  return false;
}

}  // namespace mcq::explorer
