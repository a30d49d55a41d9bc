#pragma once
// A set of cells inside one scan's bounding box, stored as a bitmap. The cells a
// ray walk visits are neighbours, so test-and-set on a bitmap stays in cache where a
// hash set would miss on almost every insert (the dominant cost of free-space
// clearing). Falls back to a hash set when the box is too large for memory.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mapping/flat_key_set.hpp"

namespace mcq::mapping {

class DenseCellSet {
 public:
  /// Clears the set and sizes it for packed keys within [lo, hi] (inclusive, per
  /// axis key components). Uses the bitmap if the box holds <= max_bitmap_cells.
  void reset(const std::uint32_t lo[3], const std::uint32_t hi[3], std::size_t max_bitmap_cells);

  /// Inserts a packed key (mapping/key_utils.hpp); true if it was not present.
  bool insert(std::uint64_t packed_key) {
    if (!dense_) return fallback_.insert(packed_key);
    const std::size_t i = index(packed_key);
    std::uint64_t& w = bits_[i >> 6];
    const std::uint64_t m = 1ull << (i & 63u);
    if (w & m) return false;
    w |= m;
    keys_.push_back(packed_key);
    return true;
  }

  /// Bitmap fast path for a ray walk: linear index of a packed key and the index
  /// change of a +1 step along each axis (valid while usesBitmap()).
  std::size_t indexOf(std::uint64_t packed_key) const { return index(packed_key); }
  std::size_t stride(int axis) const { return axis == 0 ? ny_ * nz_ : (axis == 1 ? nz_ : 1); }
  bool insertIndexed(std::size_t i, std::uint64_t packed_key) {
    std::uint64_t& w = bits_[i >> 6];
    const std::uint64_t m = 1ull << (i & 63u);
    if (w & m) return false;
    w |= m;
    keys_.push_back(packed_key);
    return true;
  }

  std::size_t size() const { return dense_ ? keys_.size() : fallback_.size(); }
  /// Keys in insertion order.
  const std::vector<std::uint64_t>& keys() const { return dense_ ? keys_ : fallback_.keys(); }
  bool usesBitmap() const { return dense_; }

 private:
  std::size_t index(std::uint64_t p) const {
    const std::size_t x = (p & 0xFFFFu) - lo_[0];
    const std::size_t y = ((p >> 16) & 0xFFFFu) - lo_[1];
    const std::size_t z = ((p >> 32) & 0xFFFFu) - lo_[2];
    return (x * ny_ + y) * nz_ + z;
  }

  bool dense_ = false;
  std::size_t lo_[3] = {0, 0, 0};
  std::size_t ny_ = 0, nz_ = 0;
  std::vector<std::uint64_t> bits_;
  std::vector<std::uint64_t> keys_;
  FlatKeySet fallback_;
};

}  // namespace mcq::mapping
