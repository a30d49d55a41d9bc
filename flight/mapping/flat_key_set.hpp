#pragma once
// Open-addressing hash set of packed OcTree keys. Unlike octomap::KeySet
// (std::unordered_set) it does not allocate per insertion and it clears in time
// proportional to its size, so one instance is reused scan after scan.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mcq::mapping {

class FlatKeySet {
 public:
  explicit FlatKeySet(std::size_t initial_capacity = 1u << 16);

  /// Inserts a packed key; returns true when it was not present.
  bool insert(std::uint64_t packed_key);
  bool contains(std::uint64_t packed_key) const;
  /// Removes every key; O(size()), keeps the memory.
  void clear();

  std::size_t size() const { return keys_.size(); }
  bool empty() const { return keys_.empty(); }
  /// Keys in insertion order.
  const std::vector<std::uint64_t>& keys() const { return keys_; }

 private:
  static constexpr std::uint64_t kEmpty = ~0ull;
  std::size_t slotOf(std::uint64_t key) const;
  void grow();

  std::vector<std::uint64_t> table_;
  std::vector<std::uint64_t> keys_;
  std::size_t mask_ = 0;
  unsigned shift_ = 0;
};

}  // namespace mcq::mapping
