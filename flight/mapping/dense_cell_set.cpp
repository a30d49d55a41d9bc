#include "mapping/dense_cell_set.hpp"

#include <algorithm>

namespace mcq::mapping {

void DenseCellSet::reset(const std::uint32_t lo[3], const std::uint32_t hi[3],
                         std::size_t max_bitmap_cells) {
  // Clear what the previous scan set: per key if few, else the whole bitmap.
  if (dense_) {
    if (keys_.size() * 64 < bits_.size()) {
      for (std::uint64_t p : keys_) bits_[index(p) >> 6] = 0;
    } else {
      std::fill(bits_.begin(), bits_.end(), 0ull);
    }
  }
  keys_.clear();
  fallback_.clear();
  const std::size_t nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
  dense_ = nx * ny * nz <= max_bitmap_cells;
  if (!dense_) return;
  for (int i = 0; i < 3; ++i) lo_[i] = lo[i];
  ny_ = ny;
  nz_ = nz;
  const std::size_t words = (nx * ny * nz + 63) / 64;
  // Growing zero-fills the new words; shrinking keeps the (already zeroed) memory.
  if (bits_.size() < words) bits_.resize(words, 0ull);
}

}  // namespace mcq::mapping
