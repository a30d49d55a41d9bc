#pragma once
// A set of packed keys that remembers its insertion order: the map core's
// HashMap with no value, plus the list of keys. Unlike octomap::KeySet
// (std::unordered_set) it allocates nothing per insertion and clears in time
// proportional to its size, so one instance is reused scan after scan; the
// list gives callers a deterministic order that does not depend on the hash.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "map_core/hash_map.hpp"

namespace mcq::map_core {

class KeySet {
 public:
  explicit KeySet(std::size_t initial_capacity = 1u << 16);

  /// Inserts a packed key (never kNoKey); true when it was not present.
  bool insert(std::uint64_t key) {
    if (!table_.insert(key, {}).second) return false;
    keys_.push_back(key);
    return true;
  }
  bool contains(std::uint64_t key) const { return table_.contains(key); }
  /// Removes every key; O(size()), keeps the memory.
  void clear();

  std::size_t size() const { return keys_.size(); }
  bool empty() const { return keys_.empty(); }
  /// Keys in insertion order.
  const std::vector<std::uint64_t>& keys() const { return keys_; }
  std::size_t memoryBytes() const {
    return table_.memoryBytes() + keys_.capacity() * sizeof(std::uint64_t);
  }

 private:
  struct NoValue {};
  HashMap<NoValue> table_;
  std::vector<std::uint64_t> keys_;
};

}  // namespace mcq::map_core
