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
  std::size_t capacity() const { return slots_.size(); }
  std::size_t memoryBytes() const { return slots_.size() * sizeof(Slot); }
  bool empty() const { return size_ == 0; }

  void clear() {
    for (Slot& s : slots_) s.key = kEmpty;
    size_ = 0;
  }
  // Empties the map and gives its memory back down to `capacity` slots.
  void reset(std::size_t capacity) {
    slots_.clear();
    slots_.shrink_to_fit();
    rehash(roundUp(capacity));
  }

  // Pointer to the value or nullptr. Invalidated by any insertion.
  V* find(std::uint64_t key) {
    std::size_t i = slot(key);
    while (true) {
      Slot& s = slots_[i];
      if (s.key == key) return &s.value;
      if (s.key == kEmpty) return nullptr;
      i = (i + 1) & mask_;
    }
  }
  const V* find(std::uint64_t key) const { return const_cast<FlatMap*>(this)->find(key); }

  // Inserts `init` if absent. Returns the value and whether it was inserted.
  // The reference is invalidated by the next insertion.
  std::pair<V*, bool> insert(std::uint64_t key, const V& init) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(slots_.size() * 2);
    std::size_t i = slot(key);
    while (true) {
      Slot& s = slots_[i];
      if (s.key == key) return {&s.value, false};
      if (s.key == kEmpty) {
        s.key = key;
        s.value = init;
        ++size_;
        return {&s.value, true};
      }
      i = (i + 1) & mask_;
    }
  }

  // Visits every (key, value) pair; order is unspecified.
  template <typename F>
  void forEach(F&& f) {
    for (Slot& s : slots_)
      if (s.key != kEmpty) f(s.key, s.value);
  }

 private:
  // Key and value side by side: a probe touches one cache line, not two
  // (the D*+ node table is probed 26 times per expansion).
  struct Slot {
    std::uint64_t key = kEmpty;
    V value{};
  };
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
    std::vector<Slot> old(capacity);
    old.swap(slots_);
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    size_ = 0;
    for (Slot& o : old) {
      if (o.key == kEmpty) continue;
      std::size_t j = slot(o.key);
      while (slots_[j].key != kEmpty) j = (j + 1) & mask_;
      slots_[j].key = o.key;
      slots_[j].value = std::move(o.value);
      ++size_;
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
  unsigned shift_ = 64;
};

}  // namespace mcq::planner
