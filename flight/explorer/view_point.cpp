#include "explorer/view_point.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>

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
  // Likewise each slice dx of the sphere is |dy| <= y_half (-1: empty slice).
  y_half_.assign(static_cast<std::size_t>(w), -1);
  for (const Offset& o : sphere_) {
    int& h = y_half_[static_cast<std::size_t>(o.dx + reach_)];
    h = std::max(h, std::abs(o.dy));
  }
}

// The occupied cells around one query's start, copied out of the reader's block
// words into columns: one 64-bit word per (x, y), bit z - origin. A query's
// steps (one cell apart) read cubes that share most of their 8^3 blocks, so each
// block is copied once, when a step first needs it; a step then reads one word
// per row (x, y) of its sphere's disc that holds an occupied cell. Before, each
// step looked up its ~22 blocks again (plus a 27-sample all-clear test) and
// walked their words byte by byte: ~6,000 instructions and many cache misses a
// step on the flown bench (2.6 steps a query). Off the key range nothing is set:
// cells there are never read.
class ViewPointClearance::Columns {
 public:
  Columns(CellStateReader& reader, const int start[3], int margin, Scratch& scratch)
      : reader_(reader), width_(2 * margin + 1), s_(scratch) {
    constexpr int kEdge = static_cast<int>(CellStateReader::kBlockEdge);
    for (int a = 0; a < 3; ++a) {
      origin_[a] = start[a] - margin;
      b0_[a] = std::max(origin_[a], 0) / kEdge;
      nb_[a] = std::min(start[a] + margin, 0xFFFF) / kEdge - b0_[a] + 1;
    }
    s_.cols.assign(static_cast<std::size_t>(width_ * width_), 0);
    s_.rows.assign(static_cast<std::size_t>(width_), 0);
    s_.loaded.assign(static_cast<std::size_t>(nb_[0] * nb_[1] * nb_[2]), 0);
  }
  static bool fits(int margin) { return 2 * margin + 1 <= 64; }
  /// Copies in the blocks overlapping [lo, hi] (key coordinates, inside the
  /// window and the key range) not copied yet.
  void need(const int lo[3], const int hi[3]) {
    constexpr int kEdge = static_cast<int>(CellStateReader::kBlockEdge);
    for (int bx = lo[0] / kEdge; bx <= hi[0] / kEdge; ++bx)
      for (int by = lo[1] / kEdge; by <= hi[1] / kEdge; ++by)
        for (int bz = lo[2] / kEdge; bz <= hi[2] / kEdge; ++bz) {
          std::uint8_t& done = s_.loaded[static_cast<std::size_t>(
              ((bx - b0_[0]) * nb_[1] + (by - b0_[1])) * nb_[2] + (bz - b0_[2]))];
          if (done) continue;
          done = 1;
          copyBlock(bx, by, bz);
        }
  }
  /// Bit y - origin: the row (x, y) holds an occupied cell (of the copied blocks).
  std::uint64_t rows(int x) const { return s_.rows[static_cast<std::size_t>(x - origin_[0])]; }
  /// Bit z - origin: cell (x, y, z) is occupied.
  std::uint64_t col(int x, int y) const {
    return s_.cols[static_cast<std::size_t>((x - origin_[0]) * width_ + (y - origin_[1]))];
  }
  int origin(int a) const { return origin_[a]; }

 private:
  void copyBlock(int bx, int by, int bz) {
    constexpr int kEdge = static_cast<int>(CellStateReader::kBlockEdge);
    // Valid until the reader's next lookup: used up here.
    const std::uint64_t* occ = reader_.occupiedBits(
        octomap::OcTreeKey(static_cast<octomap::key_type>(bx * kEdge), static_cast<octomap::key_type>(by * kEdge),
                           static_cast<octomap::key_type>(bz * kEdge)));
    if (occ == nullptr) return;
    const int shift = bz * kEdge - origin_[2];  // bit of the block's z = 0 in a column
    const int y_lo = std::max(by * kEdge, origin_[1]), y_hi = std::min(by * kEdge + kEdge - 1, origin_[1] + width_ - 1);
    const std::uint64_t y_bytes =
        (~std::uint64_t{0} >> (8 * (kEdge - 1 - y_hi % kEdge))) & (~std::uint64_t{0} << (8 * (y_lo % kEdge)));
    for (int x = std::max(bx * kEdge, origin_[0]); x <= std::min(bx * kEdge + kEdge - 1, origin_[0] + width_ - 1);
         ++x) {
      std::uint64_t word = occ[x % kEdge] & y_bytes;
      while (word != 0) {
        const int yl = __builtin_ctzll(word) >> 3;
        const std::uint64_t z_bits = (word >> (8 * yl)) & 0xFFu;
        word &= ~(std::uint64_t{0xFF} << (8 * yl));
        const int y = by * kEdge + yl;
        // z below the window drops out to the right; above it is never read.
        const std::uint64_t in_col = shift >= 0 ? (shift < 64 ? z_bits << shift : 0) : z_bits >> -shift;
        if (in_col == 0) continue;
        s_.cols[static_cast<std::size_t>((x - origin_[0]) * width_ + (y - origin_[1]))] |= in_col;
        s_.rows[static_cast<std::size_t>(x - origin_[0])] |= std::uint64_t{1} << (y - origin_[1]);
      }
    }
  }

  CellStateReader& reader_;
  int width_;
  Scratch& s_;
  int origin_[3], b0_[3], nb_[3];
};

bool ViewPointClearance::pushFrom(Columns& cols, const int k[3], std::int64_t push[3]) const {
  int lo[3], hi[3];  // the sphere's cube, within the key range (cells off it are never read)
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(k[a] - reach_, 0);
    hi[a] = std::min(k[a] + reach_, 0xFFFF);
  }
  cols.need(lo, hi);
  const int w = 2 * reach_ + 1;
  const int oy = cols.origin(1), oz = cols.origin(2);
  bool any = false;
  for (int x = lo[0]; x <= hi[0]; ++x) {
    const int dx = x - k[0];
    // The rows (x, y) of the sphere's disc that hold an occupied cell.
    const int yh = y_half_[static_cast<std::size_t>(dx + reach_)];
    const int y0 = std::max(lo[1], k[1] - yh), y1 = std::min(hi[1], k[1] + yh);
    if (y0 > y1) continue;
    std::uint64_t rows = cols.rows(x) & (~std::uint64_t{0} >> (63 - (y1 - oy))) & (~std::uint64_t{0} << (y0 - oy));
    for (; rows != 0; rows &= rows - 1u) {
      const int y = oy + __builtin_ctzll(rows);
      const int dy = y - k[1];
      const int h = z_half_[static_cast<std::size_t>((dx + reach_) * w + (dy + reach_))];
      if (h < 0) continue;
      // The row's z extent in the sphere and the key range, as bits of the column.
      const int z0 = std::max(lo[2], k[2] - h) - oz, z1 = std::min(hi[2], k[2] + h) - oz;
      std::uint64_t c = cols.col(x, y) & (~std::uint64_t{0} >> (63 - z1)) & (~std::uint64_t{0} << z0);
      if (c == 0) continue;
      any = true;
      // Each cell adds -(r2 - 4 |o|^2) o; dx and dy are the row's, so sum the
      // weights and the weighted dz over the row first (integers: exact).
      const std::int64_t row_r2 = r2_ - 4 * (dx * dx + dy * dy);
      std::int64_t sum_w = 0, sum_wz = 0;
      for (; c != 0; c &= c - 1u) {
        const std::int64_t dz = oz + __builtin_ctzll(c) - k[2];
        const std::int64_t wt = row_r2 - 4 * dz * dz;  // > 0
        sum_w += wt;
        sum_wz += wt * dz;
      }
      push[0] -= sum_w * dx;
      push[1] -= sum_w * dy;
      push[2] -= sum_wz;
    }
  }
  return any;
}

bool ViewPointClearance::pushByCells(CellStateReader& reader, const int k[3], std::int64_t push[3]) const {
  bool any = false;
  for (const Offset& o : sphere_) {
    const int x = k[0] + o.dx, y = k[1] + o.dy, z = k[2] + o.dz;
    if (x < 0 || y < 0 || z < 0 || x > 0xFFFF || y > 0xFFFF || z > 0xFFFF) continue;
    if (reader.state(octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                        static_cast<octomap::key_type>(z))) != CellState::Occupied)
      continue;
    any = true;
    const std::int64_t wt = r2_ - o.d2;
    push[0] -= wt * o.dx;
    push[1] -= wt * o.dy;
    push[2] -= wt * o.dz;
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
  // Every cube the steps below read lies within reach + max_steps of start.
  const int margin = reach_ + max_steps_;
  std::optional<Columns> cols;
  if (Columns::fits(margin)) cols.emplace(reader, k, margin, scratch_);
  for (int step = 0; step <= max_steps_; ++step) {
    octomap::OcTreeKey key;
    if (!keyAt(k[0], k[1], k[2], key)) return false;
    const bool free = reader.state(key) == CellState::Free;
    // Push away from the occupied cells in the sphere, the nearest weighing most.
    // (A point far from every wall finds none: no separate all-clear test.)
    std::int64_t push[3] = {0, 0, 0};
    if (!(cols ? pushFrom(*cols, k, push) : pushByCells(reader, k, push))) {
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
