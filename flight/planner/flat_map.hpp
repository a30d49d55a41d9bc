#pragma once
// Open-addressing hash map from a packed 64-bit cell key to a small value.
// The planners touch each cell many times per expansion; std::unordered_map's
// node allocation and pointer chasing dominated the search time, so we keep
// keys and values in two flat arrays with linear probing. No erase: callers
// store a sentinel value instead (the planners never need to forget a cell).
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace mcq::planner {

template <typename V>
class FlatMap {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  explicit FlatMap(std::size_t initial_capacity = 1024) { rehash(roundUp(initial_capacity)); }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return keys_.size(); }
  std::size_t memoryBytes() const { return keys_.size() * (sizeof(std::uint64_t) + sizeof(V)); }
  bool empty() const { return size_ == 0; }

  void clear() {
    std::fill(keys_.begin(), keys_.end(), kEmpty);
    size_ = 0;
  }
  // Empties the map and gives its memory back down to `capacity` slots.
  void reset(std::size_t capacity) {
    keys_.clear();
    values_.clear();
    keys_.shrink_to_fit();
    values_.shrink_to_fit();
    rehash(roundUp(capacity));
  }

  // Pointer to the value or nullptr. Invalidated by any insertion.
  V* find(std::uint64_t key) {
    std::size_t i = slot(key);
    while (true) {
      const std::uint64_t k = keys_[i];
      if (k == key) return &values_[i];
      if (k == kEmpty) return nullptr;
      i = (i + 1) & mask_;
    }
  }
  const V* find(std::uint64_t key) const { return const_cast<FlatMap*>(this)->find(key); }

  // Inserts `init` if absent. Returns the value and whether it was inserted.
  // The reference is invalidated by the next insertion.
  std::pair<V*, bool> insert(std::uint64_t key, const V& init) {
    if ((size_ + 1) * 2 > keys_.size()) rehash(keys_.size() * 2);
    std::size_t i = slot(key);
    while (true) {
      const std::uint64_t k = keys_[i];
      if (k == key) return {&values_[i], false};
      if (k == kEmpty) {
        keys_[i] = key;
        values_[i] = init;
        ++size_;
        return {&values_[i], true};
      }
      i = (i + 1) & mask_;
    }
  }

  // Visits every (key, value) pair; order is unspecified.
  template <typename F>
  void forEach(F&& f) {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] != kEmpty) f(keys_[i], values_[i]);
  }

 private:
  static std::size_t roundUp(std::size_t n) {
    std::size_t c = 16;
    while (c < n) c <<= 1;
    return c;
  }
  std::size_t slot(std::uint64_t key) const {
    // Fibonacci hashing: packed cell keys are highly regular.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void rehash(std::size_t capacity) {
    std::vector<std::uint64_t> old_keys(capacity, kEmpty);
    std::vector<V> old_values(capacity);
    old_keys.swap(keys_);
    old_values.swap(values_);
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    size_ = 0;
    for (std::size_t i = 0; i < old_keys.size(); ++i) {
      if (old_keys[i] == kEmpty) continue;
      std::size_t j = slot(old_keys[i]);
      while (keys_[j] != kEmpty) j = (j + 1) & mask_;
      keys_[j] = old_keys[i];
      values_[j] = std::move(old_values[i]);
      ++size_;
    }
  }

  std::vector<std::uint64_t> keys_;
  std::vector<V> values_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
  unsigned shift_ = 64;
};

}  // namespace mcq::planner
