#include "mapping/flat_key_set.hpp"

#include <algorithm>

namespace mcq::mapping {

namespace {
std::size_t roundUpPow2(std::size_t n) {
  std::size_t c = 16;
  while (c < n) c <<= 1;
  return c;
}
unsigned log2Of(std::size_t pow2) {
  unsigned b = 0;
  while ((std::size_t{1} << b) < pow2) ++b;
  return b;
}
}  // namespace

FlatKeySet::FlatKeySet(std::size_t initial_capacity) {
  const std::size_t cap = roundUpPow2(initial_capacity);
  table_.assign(cap, kEmpty);
  mask_ = cap - 1;
  shift_ = 64u - log2Of(cap);
  keys_.reserve(cap / 2);
}

std::size_t FlatKeySet::slotOf(std::uint64_t key) const {
  // Fibonacci hashing: the high bits of the product mix all three key components.
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
}

bool FlatKeySet::insert(std::uint64_t key) {
  if ((keys_.size() + 1) * 2 > table_.size()) grow();
  std::size_t s = slotOf(key);
  while (true) {
    const std::uint64_t v = table_[s];
    if (v == key) return false;
    if (v == kEmpty) {
      table_[s] = key;
      keys_.push_back(key);
      return true;
    }
    s = (s + 1) & mask_;
  }
}

bool FlatKeySet::contains(std::uint64_t key) const {
  std::size_t s = slotOf(key);
  while (true) {
    const std::uint64_t v = table_[s];
    if (v == key) return true;
    if (v == kEmpty) return false;
    s = (s + 1) & mask_;
  }
}

void FlatKeySet::clear() {
  // Linear probing without tombstones: emptying the occupied slots restores the table.
  if (keys_.size() * 8 > table_.size()) {
    std::fill(table_.begin(), table_.end(), kEmpty);
  } else {
    for (std::uint64_t k : keys_) {
      std::size_t s = slotOf(k);
      while (table_[s] != k) s = (s + 1) & mask_;
      table_[s] = kEmpty;
    }
  }
  keys_.clear();
}

void FlatKeySet::grow() {
  const std::size_t cap = table_.size() * 2;
  table_.assign(cap, kEmpty);
  mask_ = cap - 1;
  shift_ = 64u - log2Of(cap);
  for (std::uint64_t k : keys_) {
    std::size_t s = slotOf(k);
    while (table_[s] != kEmpty) s = (s + 1) & mask_;
    table_[s] = k;
  }
}

}  // namespace mcq::mapping
