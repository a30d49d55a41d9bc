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
  // Likewise each slice dx of the sphere is |dy| <= y_half (-1: empty slice).
  y_half_.assign(static_cast<std::size_t>(w), -1);
  for (const Offset& o : sphere_) {
    int& h = y_half_[static_cast<std::size_t>(o.dx + reach_)];
    h = std::max(h, std::abs(o.dy));
  }
}

// The occupied words of the blocks one query may read, each taken from the reader
// once. The query's cubes (one per step, one cell apart) share most of their 8^3
// blocks: looked up per step, a query cost ~60 hash lookups (22.5 blocks a step
// plus the 27 samples of the old all-clear test, 2.6 steps on the flown bench).
// The words are copied: the reader's pointers last only until its next lookup.
class ViewPointClearance::Window {
 public:
  Window(CellStateReader& reader, const int k[3], int margin) : reader_(reader) {
    constexpr int kEdge = static_cast<int>(CellStateReader::kBlockEdge);
    for (int a = 0; a < 3; ++a) {
      b0_[a] = std::max(k[a] - margin, 0) / kEdge;
      n_[a] = std::min(k[a] + margin, 0xFFFF) / kEdge - b0_[a] + 1;
    }
    const std::size_t n = static_cast<std::size_t>(n_[0] * n_[1] * n_[2]);
    if (n > kLocal) {
      heap_state_.assign(n, kUnread);
      heap_words_.resize(n);
      state_ = heap_state_.data();
      words_ = heap_words_.data();
    } else {
      std::fill(local_state_, local_state_ + n, kUnread);
      state_ = local_state_;
      words_ = local_words_;
    }
  }
  /// Block (bx, by, bz) (block coordinates, inside the window): its occupied words,
  /// nullptr if it has no occupied cell.
  const std::uint64_t* words(int bx, int by, int bz) {
    const std::size_t i =
        static_cast<std::size_t>(((bx - b0_[0]) * n_[1] + (by - b0_[1])) * n_[2] + (bz - b0_[2]));
    if (state_[i] == kUnread) {
      constexpr int kEdge = static_cast<int>(CellStateReader::kBlockEdge);
      const std::uint64_t* occ = reader_.occupiedBits(
          octomap::OcTreeKey(static_cast<octomap::key_type>(bx * kEdge), static_cast<octomap::key_type>(by * kEdge),
                             static_cast<octomap::key_type>(bz * kEdge)));
      state_[i] = occ == nullptr ? kClear : kCopied;
      if (occ != nullptr) std::copy(occ, occ + 8, words_[i].w);
    }
    return state_[i] == kClear ? nullptr : words_[i].w;
  }

 private:
  static constexpr std::uint8_t kUnread = 0, kClear = 1, kCopied = 2;
  // 4^3 blocks cover a query with reach + steps <= 12 cells (the flight's 1.2 m
  // clearance and 1 m shift at 0.2 m: 7 + 5); larger ones use the heap.
  static constexpr std::size_t kLocal = 64;
  struct Words {
    std::uint64_t w[8];
  };
  CellStateReader& reader_;
  int b0_[3], n_[3];
  std::uint8_t* state_;
  Words* words_;
  std::uint8_t local_state_[kLocal];
  Words local_words_[kLocal];
  std::vector<std::uint8_t> heap_state_;
  std::vector<Words> heap_words_;
};

bool ViewPointClearance::pushFrom(Window& window, const int k[3], std::int64_t push[3]) const {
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
      // A column of up to 8 blocks along z: a row (x, y) of it is one 64-bit word,
      // bit 8 j + z of block j.
      for (int bz0 = lo[2] / kEdge; bz0 <= hi[2] / kEdge; bz0 += 8) {
        const int nb = std::min(8, hi[2] / kEdge - bz0 + 1);
        const std::uint64_t* occ[8];
        int js[8], nz = 0;
        for (int j = 0; j < nb; ++j)
          if (const std::uint64_t* words = window.words(bx, by, bz0 + j)) {
            occ[nz] = words;
            js[nz++] = j;
          }
        if (nz == 0) continue;
        const int base = bz0 * kEdge;
        const int x0 = std::max(lo[0], bx * kEdge), x1 = std::min(hi[0], bx * kEdge + kEdge - 1);
        for (int x = x0; x <= x1; ++x) {
          const int dx = x - k[0];
          // The rows (x, y) of the sphere's disc in this block: bytes y0..y1 of a word.
          const int yh = y_half_[static_cast<std::size_t>(dx + reach_)];
          const int y0 = std::max({lo[1], by * kEdge, k[1] - yh});
          const int y1 = std::min({hi[1], by * kEdge + kEdge - 1, k[1] + yh});
          if (y0 > y1) continue;
          const std::uint64_t rows_in_disc =
              (~std::uint64_t{0} >> (8 * (kEdge - 1 - y1 % kEdge))) & (~std::uint64_t{0} << (8 * (y0 % kEdge)));
          std::uint64_t any_row = 0;
          for (int j = 0; j < nz; ++j) any_row |= occ[j][x % kEdge];
          any_row &= rows_in_disc;
          while (any_row != 0) {
            // The next row (x, y) holding an occupied cell in one of the blocks.
            const int yl = __builtin_ctzll(any_row) >> 3;
            any_row &= ~(std::uint64_t{0xFF} << (8 * yl));
            const int dy = by * kEdge + yl - k[1];
            const int h = z_half_[static_cast<std::size_t>((dx + reach_) * w + (dy + reach_))];
            if (h < 0) continue;
            // The row's z extent in the sphere and the key range, as bits of the column.
            const int b0 = std::max(lo[2], k[2] - h) - base, b1 = std::min(hi[2], k[2] + h) - base;
            const int lo_bit = std::max(b0, 0), hi_bit = std::min(b1, 8 * nb - 1);
            if (lo_bit > hi_bit) continue;
            std::uint64_t col = 0;
            for (int j = 0; j < nz; ++j)
              col |= ((occ[j][x % kEdge] >> (8 * yl)) & 0xFFu) << (8 * js[j]);
            col &= (~std::uint64_t{0} >> (63 - hi_bit)) & (~std::uint64_t{0} << lo_bit);
            if (col == 0) continue;
            any = true;
            // Each cell adds -(r2 - 4 |o|^2) o; dx and dy are the row's, so sum the
            // weights and the weighted dz over the row first (integers: exact).
            const std::int64_t row_r2 = r2_ - 4 * (dx * dx + dy * dy);
            std::int64_t sum_w = 0, sum_wz = 0;
            for (; col != 0; col &= col - 1u) {
              const std::int64_t dz = base + __builtin_ctzll(col) - k[2];
              const std::int64_t wt = row_r2 - 4 * dz * dz;  // > 0
              sum_w += wt;
              sum_wz += wt * dz;
            }
            push[0] -= sum_w * dx;
            push[1] -= sum_w * dy;
            push[2] -= sum_wz;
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
  // Every cube the steps below read lies within reach + max_steps of start.
  Window window(reader, k, reach_ + max_steps_);
  for (int step = 0; step <= max_steps_; ++step) {
    octomap::OcTreeKey key;
    if (!keyAt(k[0], k[1], k[2], key)) return false;
    const bool free = reader.state(key) == CellState::Free;
    // Push away from the occupied cells in the sphere, the nearest weighing most.
    // (Blocks with no occupied cell are skipped, so a point far from every wall
    // costs the block lookups only: no separate all-clear test is needed.)
    std::int64_t push[3] = {0, 0, 0};
    if (!pushFrom(window, k, push)) {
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
