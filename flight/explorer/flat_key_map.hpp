#pragma once
// Open-addressing hash map from packed OcTree keys (48 bits) to a small value, with
// backward-shift deletion, so lookups stay at one or two cache lines and nothing is
// allocated per entry. Used for the frontier store, which is probed 26 times per
// changed cell.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mcq::explorer {

template <class V>
class FlatKeyMap {
 public:
  explicit FlatKeyMap(std::size_t initial_capacity = 1u << 12) { rehash(pow2(initial_capacity)); }

  V* find(std::uint64_t key) {
    std::size_t s = slot(key);
    while (true) {
      if (keys_[s] == key) return &values_[s];
      if (keys_[s] == kEmpty) return nullptr;
      s = (s + 1) & mask_;
    }
  }
  const V* find(std::uint64_t key) const { return const_cast<FlatKeyMap*>(this)->find(key); }

  /// Inserts or returns the existing entry; inserted tells which.
  V& emplace(std::uint64_t key, const V& value, bool& inserted) {
    if ((size_ + 1) * 2 > keys_.size()) rehash(keys_.size() * 2);
    std::size_t s = slot(key);
    while (keys_[s] != kEmpty && keys_[s] != key) s = (s + 1) & mask_;
    inserted = keys_[s] == kEmpty;
    if (inserted) {
      keys_[s] = key;
      values_[s] = value;
      ++size_;
    }
    return values_[s];
  }

  bool erase(std::uint64_t key) {
    std::size_t s = slot(key);
    while (keys_[s] != key) {
      if (keys_[s] == kEmpty) return false;
      s = (s + 1) & mask_;
    }
    // Backward shift: pull later entries of the probe run into the hole.
    std::size_t hole = s;
    std::size_t j = s;
    while (true) {
      j = (j + 1) & mask_;
      if (keys_[j] == kEmpty) break;
      const std::size_t home = slot(keys_[j]);
      // Move j into hole if its home is not in (hole, j] (cyclically).
      const bool in_range = hole <= j ? (home > hole && home <= j) : (home > hole || home <= j);
      if (!in_range) {
        keys_[hole] = keys_[j];
        values_[hole] = values_[j];
        hole = j;
      }
    }
    keys_[hole] = kEmpty;
    --size_;
    return true;
  }

  std::size_t size() const { return size_; }
  /// Empties the map, keeping its capacity.
  void clear() {
    if (size_ == 0) return;
    std::fill(keys_.begin(), keys_.end(), kEmpty);
    size_ = 0;
  }

  template <class F>
  void forEach(F&& f) const {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] != kEmpty) f(keys_[i], values_[i]);
  }

 private:
  static constexpr std::uint64_t kEmpty = ~0ull;
  static std::size_t pow2(std::size_t n) {
    std::size_t c = 16;
    while (c < n) c <<= 1;
    return c;
  }
  std::size_t slot(std::uint64_t key) const {
    // Fibonacci hashing: the high bits of the product mix all three key components.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void rehash(std::size_t cap) {
    std::vector<std::uint64_t> old_keys(cap, kEmpty);
    std::vector<V> old_values(cap);
    old_keys.swap(keys_);
    old_values.swap(values_);
    mask_ = cap - 1;
    shift_ = 64;
    for (std::size_t c = cap; c > 1; c >>= 1) --shift_;
    size_ = 0;
    bool ins = false;
    for (std::size_t i = 0; i < old_keys.size(); ++i)
      if (old_keys[i] != kEmpty) emplace(old_keys[i], old_values[i], ins);
  }

  std::vector<std::uint64_t> keys_;
  std::vector<V> values_;
  std::size_t mask_ = 0;
  unsigned shift_ = 0;
  std::size_t size_ = 0;
};

}  // namespace mcq::explorer
