#pragma once
// The one block index of the map layers (voxblox's BlockHash inside its
// Layer): block key -> dense slot 0, 1, 2, ... into the owner's own arrays of
// block data, with a direct-mapped cache of the last blocks met in front of
// the hash map. Local reads (a cell's 26 neighbours across block borders, a
// view point's sphere, a scan's rays, changed cells in Morton order) meet the
// same few blocks again and again, and the big table's probes miss the CPU
// cache. The cache has 256 entries picked by the low bits of the block
// coordinates (3 of x, 3 of y, 2 of z), so 8 x 8 x 4 neighbouring blocks never
// evict each other; which bits those are depends on how the key is packed,
// hence the Keys policy.
//
// Slots: a new block takes the last slot freed by erase() (most recent first),
// else the next unused one; clear() starts again at slot 0. The owner keeps
// its data by slot and knows from insert() when a slot is new or reused.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "map_core/hash_map.hpp"
#include "map_core/keys.hpp"

namespace mcq::map_core {

/// Block keys of keys.hpp (packCell of block coordinates: x << 42 | y << 21 | z).
struct CellBlockKeys {
  static std::size_t cacheSlot(std::uint64_t k) {
    return static_cast<std::size_t>(((k >> 42) & 0x7u) | ((k >> 18) & 0x38u) | ((k << 6) & 0xC0u));
  }
};
/// Morton codes of blocks (bit 0 from x, 1 from y, 2 from z, then again).
struct MortonBlockKeys {
  static std::size_t cacheSlot(std::uint64_t code) { return static_cast<std::size_t>(code & 0xFFu); }
};

template <class Keys = CellBlockKeys>
class BlockIndex {
 public:
  explicit BlockIndex(std::size_t initial_capacity = 1u << 12) : map_(initial_capacity) {
    clearCache();
  }

  /// The slot of a block, nullptr if it is not indexed. The pointee is valid
  /// until the next insert(), erase() or clear(). Const: the cache in front
  /// is not part of the index's value.
  const std::uint32_t* find(std::uint64_t block_key) const {
    const std::size_t c = Keys::cacheSlot(block_key);
    if (cache_keys_[c] == block_key) return &cache_slots_[c];
    const std::uint32_t* s = map_.find(block_key);
    if (s != nullptr) {
      cache_keys_[c] = block_key;
      cache_slots_[c] = *s;
    }
    return s;
  }

  /// The block's slot, taking one if the block is new (added tells which).
  /// Inline only up to the cache: callers in ray and neighbour loops stay small.
  std::uint32_t insert(std::uint64_t block_key, bool& added) {
    const std::size_t c = Keys::cacheSlot(block_key);
    if (cache_keys_[c] == block_key) {
      added = false;
      return cache_slots_[c];
    }
    return insertUncached(block_key, c, added);
  }

  /// Forgets a block; its slot is handed out again by a later insert().
  bool erase(std::uint64_t block_key) {
    const std::uint32_t* s = map_.find(block_key);
    if (s == nullptr) return false;
    free_.push_back(*s);
    key_of_slot_[*s] = kNoKey;
    map_.erase(block_key);
    const std::size_t c = Keys::cacheSlot(block_key);
    if (cache_keys_[c] == block_key) cache_keys_[c] = kNoKey;
    return true;
  }

  /// Forgets every block, keeping the memory; slots start again at 0. O(blocks).
  void clear() {
    map_.clearKeys(key_of_slot_.begin(), key_of_slot_.end());
    key_of_slot_.clear();
    free_.clear();
    clearCache();
  }

  /// Blocks indexed.
  std::size_t size() const { return map_.size(); }
  /// Slots handed out since the last clear() (an upper bound of every slot + 1).
  std::size_t slots() const { return key_of_slot_.size(); }
  /// The key of a slot's block (kNoKey if its block was erased).
  std::uint64_t keyOf(std::uint32_t slot) const { return key_of_slot_[slot]; }
  std::size_t memoryBytes() const {
    return map_.memoryBytes() + key_of_slot_.capacity() * sizeof(std::uint64_t) +
           free_.capacity() * sizeof(std::uint32_t) + sizeof(cache_keys_) + sizeof(cache_slots_);
  }

 private:
  static constexpr std::size_t kCacheSize = 256;
  [[gnu::noinline]] std::uint32_t insertUncached(std::uint64_t block_key, std::size_t c, bool& added) {
    auto [s, fresh] = map_.insert(block_key, 0);
    added = fresh;
    if (fresh) {
      if (free_.empty()) {
        *s = static_cast<std::uint32_t>(key_of_slot_.size());
        key_of_slot_.push_back(block_key);
      } else {
        *s = free_.back();
        free_.pop_back();
        key_of_slot_[*s] = block_key;
      }
    }
    cache_keys_[c] = block_key;
    cache_slots_[c] = *s;
    return *s;
  }
  void clearCache() {
    for (std::uint64_t& k : cache_keys_) k = kNoKey;
  }

  HashMap<std::uint32_t> map_;
  std::vector<std::uint64_t> key_of_slot_;  // by slot; also lets clear() run in O(blocks)
  std::vector<std::uint32_t> free_;         // erased slots, reused last first
  mutable std::uint64_t cache_keys_[kCacheSize];
  mutable std::uint32_t cache_slots_[kCacheSize];
};

}  // namespace mcq::map_core
