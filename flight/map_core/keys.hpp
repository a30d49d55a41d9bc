#pragma once
// The keys every map layer shares (voxblox's block/voxel index split): an
// OcTree cell key packed into one integer, a signed cell index packed into one
// integer, the key of the 8^3-cell block around a cell, a cell's index inside
// its block, and Morton codes. One definition each, so that the mapper, the
// frontier store, the cell-state cache and the planner's layers agree on them.
// A packed key is never ~0 (kNoKey): the hash maps use that as their empty slot.
#include <cstddef>
#include <cstdint>

#include <octomap/OcTreeKey.h>

namespace mcq::map_core {

/// No valid packed key, cell key or block key is this value (48 or 63 bits are used).
constexpr std::uint64_t kNoKey = ~std::uint64_t{0};

// ---- OcTree keys (16 bits an axis, full depth) ----

/// k0 | k1 << 16 | k2 << 32. Neighbouring keys differ by +-1, +-2^16, +-2^32,
/// which the mapper's brick code adds directly.
inline std::uint64_t packKey(const octomap::OcTreeKey& k) {
  return static_cast<std::uint64_t>(k[0]) | (static_cast<std::uint64_t>(k[1]) << 16) |
         (static_cast<std::uint64_t>(k[2]) << 32);
}
inline octomap::OcTreeKey unpackKey(std::uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p & 0xFFFFu),
                            static_cast<octomap::key_type>((p >> 16) & 0xFFFFu),
                            static_cast<octomap::key_type>((p >> 32) & 0xFFFFu));
}

namespace detail {
// Spread the 16 bits of v so that bit i lands at bit 3*i, and back.
inline std::uint64_t spreadBits3(std::uint64_t v) {
  v &= 0xFFFFu;
  v = (v | (v << 32)) & 0x001F00000000FFFFull;
  v = (v | (v << 16)) & 0x001F0000FF0000FFull;
  v = (v | (v << 8)) & 0x100F00F00F00F00Full;
  v = (v | (v << 4)) & 0x10C30C30C30C30C3ull;
  v = (v | (v << 2)) & 0x1249249249249249ull;
  return v;
}
inline std::uint64_t compactBits3(std::uint64_t v) {
  v &= 0x1249249249249249ull;
  v = (v ^ (v >> 2)) & 0x10C30C30C30C30C3ull;
  v = (v ^ (v >> 4)) & 0x100F00F00F00F00Full;
  v = (v ^ (v >> 8)) & 0x001F0000FF0000FFull;
  v = (v ^ (v >> 16)) & 0x001F00000000FFFFull;
  v = (v ^ (v >> 32)) & 0xFFFFull;
  return v;
}
}  // namespace detail

/// Morton code whose 3-bit group at level b is OcTree's computeChildIdx(key, b):
/// bit 0 from k0, bit 1 from k1, bit 2 from k2. Ascending order is the tree's
/// depth-first order, so a sorted batch is applied in one descent.
inline std::uint64_t mortonCode(const octomap::OcTreeKey& k) {
  return detail::spreadBits3(k[0]) | (detail::spreadBits3(k[1]) << 1) |
         (detail::spreadBits3(k[2]) << 2);
}
/// Inverse of mortonCode (the low 48 bits are used).
inline octomap::OcTreeKey keyFromMorton(std::uint64_t m) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(detail::compactBits3(m)),
                            static_cast<octomap::key_type>(detail::compactBits3(m >> 1)),
                            static_cast<octomap::key_type>(detail::compactBits3(m >> 2)));
}
/// Morton code from a packed key.
inline std::uint64_t mortonFromPacked(std::uint64_t p) {
  return detail::spreadBits3(p & 0xFFFFu) | (detail::spreadBits3((p >> 16) & 0xFFFFu) << 1) |
         (detail::spreadBits3((p >> 32) & 0xFFFFu) << 2);
}

// ---- Signed cell indices (any depth: the planning grid, block coordinates) ----

struct CellIndex {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;

  friend bool operator==(const CellIndex& a, const CellIndex& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend bool operator!=(const CellIndex& a, const CellIndex& b) { return !(a == b); }
  CellIndex operator+(const CellIndex& o) const { return {x + o.x, y + o.y, z + o.z}; }
};

/// 21 bits an axis, offset by 2^20: x << 42 | y << 21 | z. The planners add
/// precomputed packCell(c + d) - packCell(c) deltas to step to a neighbour.
inline std::uint64_t packCell(const CellIndex& c) {
  constexpr std::int64_t kOff = 1 << 20;
  return (static_cast<std::uint64_t>(c.x + kOff) << 42) |
         (static_cast<std::uint64_t>(c.y + kOff) << 21) | static_cast<std::uint64_t>(c.z + kOff);
}
inline CellIndex unpackCell(std::uint64_t k) {
  constexpr std::int64_t kOff = 1 << 20;
  constexpr std::uint64_t kMask = (1u << 21) - 1;
  return {static_cast<std::int32_t>(static_cast<std::int64_t>((k >> 42) & kMask) - kOff),
          static_cast<std::int32_t>(static_cast<std::int64_t>((k >> 21) & kMask) - kOff),
          static_cast<std::int32_t>(static_cast<std::int64_t>(k & kMask) - kOff)};
}

// ---- 8^3-cell blocks ----
// A block is the subtree of an octree node three levels above its cells, so
// one descent fills it. 8 measured better than 4 and 16 (explorer, planner).

constexpr unsigned kBlockBits = 3;
constexpr unsigned kBlockEdge = 1u << kBlockBits;  ///< cells a side
constexpr unsigned kBlockMask = kBlockEdge - 1u;
constexpr std::size_t kBlockCells = std::size_t{1} << (3 * kBlockBits);  ///< 512

/// Block coordinates of a cell (arithmetic shift: floor division for negatives).
inline CellIndex blockOf(const CellIndex& c) {
  return {c.x >> kBlockBits, c.y >> kBlockBits, c.z >> kBlockBits};
}
/// The block key: packCell of the block coordinates, for signed cells and
/// OcTree keys alike (the latter's blocks are 0..8191 an axis).
inline std::uint64_t blockKey(const CellIndex& c) { return packCell(blockOf(c)); }
inline std::uint64_t blockKey(const octomap::OcTreeKey& k) {
  return packCell({static_cast<std::int32_t>(k[0] >> kBlockBits),
                   static_cast<std::int32_t>(k[1] >> kBlockBits),
                   static_cast<std::int32_t>(k[2] >> kBlockBits)});
}

/// A cell's index in its block from its offsets (0..7 each): x major, z minor,
/// so a row of z is 8 consecutive entries and word x of a 512-bit mask holds
/// the y-z plane x.
inline std::size_t indexInBlock(unsigned x, unsigned y, unsigned z) {
  return (static_cast<std::size_t>(x) << (2 * kBlockBits)) | (y << kBlockBits) | z;
}
inline std::size_t indexInBlock(const CellIndex& c) {
  return indexInBlock(static_cast<unsigned>(c.x) & kBlockMask, static_cast<unsigned>(c.y) & kBlockMask,
                      static_cast<unsigned>(c.z) & kBlockMask);
}
inline std::size_t indexInBlock(const octomap::OcTreeKey& k) {
  return indexInBlock(k[0] & kBlockMask, k[1] & kBlockMask, k[2] & kBlockMask);
}

}  // namespace mcq::map_core
