#pragma once
// The one hash map of the map layers: open addressing from a packed 64-bit key
// (map_core/keys.hpp) to a small value. std::unordered_map's node per entry
// and pointer chasing dominated the frontier and planner searches; here key
// and value sit side by side in one flat array (a probe touches one cache
// line: the D*+ node table is probed 26 times an expansion), with linear
// probing and backward-shift erase (no tombstones, so probe runs stay short).
//
// Iteration order is part of the contract: forEach visits slots in order, and
// which slot a key lands in follows from the hash (Fibonacci: the high bits of
// key * 2^64/phi), the capacity (a power of two, doubled when (size + 1) * 2
// would exceed it) and the order of insertions and erasures; a rehash
// re-inserts in the old slot order. Missions are replayed bit for bit through
// it (cluster lists, the planners' outside sets), so none of that may change.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "map_core/keys.hpp"

namespace mcq::map_core {

template <class V>
class HashMap {
 public:
  static constexpr std::uint64_t kEmpty = kNoKey;

  /// Capacity: a power of two >= initial_capacity, at least 16.
  explicit HashMap(std::size_t initial_capacity = 1024) { rehash(roundUp(initial_capacity)); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return slots_.size(); }
  std::size_t memoryBytes() const { return slots_.size() * sizeof(Slot); }

  /// The value or nullptr. Invalidated by any insertion or erasure.
  V* find(std::uint64_t key) {
    std::size_t i = home(key);
    while (true) {
      Slot& s = slots_[i];
      if (s.key == key) return &s.value;
      if (s.key == kEmpty) return nullptr;
      i = (i + 1) & mask_;
    }
  }
  const V* find(std::uint64_t key) const { return const_cast<HashMap*>(this)->find(key); }
  bool contains(std::uint64_t key) const { return find(key) != nullptr; }

  /// Inserts (key, init) if key is absent. Returns the value and whether it
  /// was inserted; the pointer is invalidated by the next insertion or erasure.
  std::pair<V*, bool> insert(std::uint64_t key, const V& init) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(slots_.size() * 2);
    std::size_t i = home(key);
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

  /// Removes key; false if absent. Later entries of its probe run move back
  /// into the hole, so lookups never step over deleted slots.
  bool erase(std::uint64_t key) {
    std::size_t hole = home(key);
    while (slots_[hole].key != key) {
      if (slots_[hole].key == kEmpty) return false;
      hole = (hole + 1) & mask_;
    }
    std::size_t j = hole;
    while (true) {
      j = (j + 1) & mask_;
      if (slots_[j].key == kEmpty) break;
      const std::size_t h = home(slots_[j].key);
      // j may fill the hole unless its home lies in (hole, j], cyclically.
      const bool stays = hole <= j ? (h > hole && h <= j) : (h > hole || h <= j);
      if (!stays) {
        slots_[hole] = std::move(slots_[j]);
        hole = j;
      }
    }
    slots_[hole].key = kEmpty;
    --size_;
    return true;
  }

  /// Empties the map, keeping its capacity: O(capacity).
  void clear() {
    if (size_ == 0) return;
    for (Slot& s : slots_) s.key = kEmpty;
    size_ = 0;
  }
  /// Empties the map in O(keys) when the caller knows every key it holds
  /// (entries equal to kEmpty are skipped): a key is found by probing from its
  /// home to its own slot, and keys emptied before it only lie on that way.
  template <class It>
  void clearKeys(It begin, It end) {
    if (size_ * 8 > slots_.size()) {
      clear();
      return;
    }
    for (It it = begin; it != end; ++it) {
      const std::uint64_t k = *it;
      if (k == kEmpty) continue;
      std::size_t i = home(k);
      while (slots_[i].key != k) i = (i + 1) & mask_;
      slots_[i].key = kEmpty;
    }
    size_ = 0;
  }
  /// Empties the map and gives its memory back down to `capacity` slots.
  void reset(std::size_t capacity) {
    slots_.clear();
    slots_.shrink_to_fit();
    rehash(roundUp(capacity));
  }

  /// f(key, value) for every entry, in slot order (see the top of the file).
  template <class F>
  void forEach(F&& f) {
    for (Slot& s : slots_)
      if (s.key != kEmpty) f(s.key, s.value);
  }
  template <class F>
  void forEach(F&& f) const {
    for (const Slot& s : slots_)
      if (s.key != kEmpty) f(s.key, s.value);
  }

 private:
  struct Slot {
    std::uint64_t key = kEmpty;
    [[no_unique_address]] V value{};  // an empty V (a set) takes no room
  };
  static std::size_t roundUp(std::size_t n) {
    std::size_t c = 16;
    while (c < n) c <<= 1;
    return c;
  }
  std::size_t home(std::uint64_t key) const {
    // Fibonacci hashing: packed keys are highly regular, the product's high
    // bits mix all three components.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity);
    old.swap(slots_);
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    size_ = 0;
    for (Slot& o : old) {  // in the old slot order
      if (o.key == kEmpty) continue;
      std::size_t j = home(o.key);
      while (slots_[j].key != kEmpty) j = (j + 1) & mask_;
      slots_[j] = std::move(o);
      ++size_;
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
  unsigned shift_ = 64;
};

}  // namespace mcq::map_core
