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
  // d2 grows with |dz| at fixed (dx, dy), so each row of the sphere is |dz| <= z_half.
  const int w = 2 * reach_ + 1;
  z_half_.assign(static_cast<std::size_t>(w * w), -1);
  for (const Offset& o : sphere_) {
    int& h = z_half_[static_cast<std::size_t>((o.dx + reach_) * w + (o.dy + reach_))];
    h = std::max(h, std::abs(o.dz));
  }
}

bool ViewPointClearance::pushFrom(CellStateReader& reader, const int k[3], std::int64_t push[3]) const {
  constexpr int kEdge = static_cast<int>(CellStateReader::kBlockEdge);
  int lo[3], hi[3];  // the sphere's cube, within the key range (cells off it are never read)
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(k[a] - reach_, 0);
    hi[a] = std::min(k[a] + reach_, 0xFFFF);
  }
  const int w = 2 * reach_ + 1;
  bool any = false;
  for (int bx = lo[0] / kEdge; bx <= hi[0] / kEdge; ++bx)
    for (int by = lo[1] / kEdge; by <= hi[1] / kEdge; ++by)
      for (int bz = lo[2] / kEdge; bz <= hi[2] / kEdge; ++bz) {
        const std::uint64_t* occ = reader.occupiedBits(
            octomap::OcTreeKey(static_cast<octomap::key_type>(bx * kEdge), static_cast<octomap::key_type>(by * kEdge),
                               static_cast<octomap::key_type>(bz * kEdge)));
        if (occ == nullptr) continue;
        const int x0 = std::max(lo[0], bx * kEdge), x1 = std::min(hi[0], bx * kEdge + kEdge - 1);
        const int y0 = std::max(lo[1], by * kEdge), y1 = std::min(hi[1], by * kEdge + kEdge - 1);
        // Bytes y0..y1 of a word: the rows of z the cube covers.
        const std::uint64_t rows_in_cube =
            (~std::uint64_t{0} >> (8 * (kEdge - 1 - y1 % kEdge))) & (~std::uint64_t{0} << (8 * (y0 % kEdge)));
        for (int x = x0; x <= x1; ++x) {
          std::uint64_t word = occ[x % kEdge] & rows_in_cube;
          const int dx = x - k[0];
          while (word != 0) {
            // The next row (x, y) holding an occupied cell: one bit per z.
            const int yl = __builtin_ctzll(word) >> 3;
            unsigned row = static_cast<unsigned>(word >> (8 * yl)) & 0xFFu;
            word &= ~(std::uint64_t{0xFF} << (8 * yl));
            const int dy = by * kEdge + yl - k[1];
            const int h = z_half_[static_cast<std::size_t>((dx + reach_) * w + (dy + reach_))];
            if (h < 0) continue;
            const int z0 = std::max({lo[2], bz * kEdge, k[2] - h});
            const int z1 = std::min({hi[2], bz * kEdge + kEdge - 1, k[2] + h});
            if (z0 > z1) continue;
            row &= ((1u << (z1 - z0 + 1)) - 1u) << (z0 % kEdge);
            for (; row != 0; row &= row - 1u) {
              const int dz = bz * kEdge + __builtin_ctz(row) - k[2];
              any = true;
              const std::int64_t wt = r2_ - 4 * (dx * dx + dy * dy + dz * dz);  // > 0
              push[0] -= wt * dx;
              push[1] -= wt * dy;
              push[2] -= wt * dz;
            }
          }
        }
      }
  return any;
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
    if (!pushFrom(reader, k, push)) {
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
