#pragma once
// One scan's cell updates as bitmaps over 16^3-cell bricks. A brick is exactly the
// subtree of an OcTree node four levels above the leaves, and the bit of a cell in
// its brick is the cell's Morton code (OcTree child order), so:
// - a ray walk sets neighbouring bits of a few cache lines (no hash per cell),
// - the bricks sorted by their own Morton code list every update in the tree's
//   depth-first order without sorting the cells (MapTree::applyBricks),
// - a subtree's updates are a contiguous bit range (child of a brick node: 8 words,
//   then 1 word, then 1 byte, then 1 bit), tested with a few ORs.
// Only touched bricks are allocated, so the memory follows the scan, not its box.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "map_core/block_index.hpp"

namespace mcq::mapping {

class ScanBricks {
 public:
  static constexpr unsigned kSideBits = 4;  ///< 16 cells a side
  static constexpr unsigned kLevels = kSideBits;  ///< tree levels inside a brick
  static constexpr unsigned kCells = 1u << (3 * kSideBits);  ///< 4096
  static constexpr unsigned kWords = kCells / 64;
  /// Bits of a 48-bit Morton code (map_core/keys.hpp) along each key axis.
  static constexpr std::uint64_t kAxisMask[3] = {0x249249249249ull, 0x492492492492ull,
                                                 0x924924924924ull};

  struct Brick {
    std::uint64_t free[kWords];
    std::uint64_t occupied[kWords];
  };
  struct Entry {
    std::uint64_t code;  ///< brick code: the Morton code of its cells >> 12
    std::uint32_t slot;
    bool has_free;
    bool has_occupied;
  };

  ScanBricks();

  /// Forgets every brick (keeps the memory).
  void clear();

  /// A cell's Morton code is (brick code << 12) | its bit in the brick.
  static std::uint64_t brickCode(std::uint64_t morton) { return morton >> (3 * kSideBits); }
  static std::uint32_t cellBit(std::uint64_t morton) {
    return static_cast<std::uint32_t>(morton & (kCells - 1u));
  }

  /// Free bitmap of the brick with this brick code, created if new. The address
  /// stays valid until clear().
  std::uint64_t* freeWords(std::uint64_t brick_code) { return bricks_[slotFor(brick_code)]->free; }
  /// Marks a cell occupied; true if it was not marked yet.
  bool setOccupied(const octomap::OcTreeKey& k);
  void setFree(const octomap::OcTreeKey& k);
  /// By Morton code, in the free or the occupied bitmap; clear never creates a brick.
  void set(std::uint64_t morton, bool occupied) {
    Brick& b = *bricks_[slotFor(brickCode(morton))];
    (occupied ? b.occupied : b.free)[cellBit(morton) >> 6] |= 1ull << (cellBit(morton) & 63u);
  }
  void clear(std::uint64_t morton, bool occupied);
  /// The brick with this code, or nullptr (never creates one).
  const Brick* find(std::uint64_t brick_code) const;

  /// After finalize(): drops the free cells that are free in `known` too and the
  /// occupied cells occupied in `known` too, and the bricks left with no cell;
  /// returns the number of cells dropped.
  std::size_t removeKnown(const ScanBricks& known);

  /// Clears the free bits of occupied cells (a hit wins over a miss), lists the
  /// bricks in Morton order (sorted()) and returns the number of free cells.
  std::size_t finalize();
  const std::vector<Entry>& sorted() const { return sorted_; }
  const Brick& brick(std::uint32_t slot) const { return *bricks_[slot]; }
  std::size_t brickCount() const { return index_.slots(); }

 private:
  std::uint32_t slotFor(std::uint64_t brick_code) {
    return brick_code == last_key_ ? last_slot_ : lookup(brick_code);
  }
  std::uint32_t lookup(std::uint64_t brick_code) {
    bool added = false;
    const std::uint32_t slot = index_.insert(brick_code, added);
    if (added) newBrick(slot);
    last_key_ = brick_code;
    last_slot_ = slot;
    return slot;
  }
  void newBrick(std::uint32_t slot);  // out of line: lookup() stays a few instructions

  static constexpr std::uint64_t kEmpty = map_core::kNoKey;
  std::vector<std::unique_ptr<Brick>> bricks_;  // by slot: stable addresses, reused scan after scan
  // Brick code -> slot. Consecutive rays cross the same few bricks; a scan
  // meets a few hundred of them, and clear() forgets them in O(bricks).
  map_core::BlockIndex<map_core::MortonBlockKeys> index_{1u << 12};
  std::uint64_t last_key_ = kEmpty;  // one-entry cache: consecutive lookups hit one brick
  std::uint32_t last_slot_ = 0;
  std::vector<Entry> sorted_;
};

}  // namespace mcq::mapping
