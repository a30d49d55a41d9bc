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

/// The last few blocks looked up and their values (slot numbers), in front of a
/// FlatKeyMap of 8^3-cell blocks keyed x | y << 16 | z << 32 (block coordinates).
/// Local reads (a cell's 26 neighbours across block borders, a view point's
/// sphere, changed cells in Morton order) meet the same few blocks again and
/// again, and the big table's probes miss the cache. Direct-mapped: 8 x 8 x 4
/// neighbouring blocks never evict each other. The owner keeps it exact: put()
/// what the map holds, drop() what it erases, clear() with the map.
class RecentBlocks {
 public:
  RecentBlocks() { clear(); }
  const std::uint32_t* find(std::uint64_t block_key) const {
    const std::size_t i = index(block_key);
    return keys_[i] == block_key ? &values_[i] : nullptr;
  }
  void put(std::uint64_t block_key, std::uint32_t value) {
    const std::size_t i = index(block_key);
    keys_[i] = block_key;
    values_[i] = value;
  }
  void drop(std::uint64_t block_key) {
    const std::size_t i = index(block_key);
    if (keys_[i] == block_key) keys_[i] = kEmpty;
  }
  void clear() { std::fill(keys_, keys_ + kSize, kEmpty); }

 private:
  static constexpr std::size_t kSize = 256;
  static constexpr std::uint64_t kEmpty = ~0ull;
  // Low 3 bits of x, 3 of y, 2 of z.
  static std::size_t index(std::uint64_t k) {
    return static_cast<std::size_t>((k & 0x7u) | ((k >> 13) & 0x38u) | ((k >> 26) & 0xC0u));
  }
  std::uint64_t keys_[kSize];
  std::uint32_t values_[kSize];
};

}  // namespace mcq::explorer
