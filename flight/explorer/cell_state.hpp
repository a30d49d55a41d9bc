#pragma once
// Reading cell states (unknown / free / occupied) from an OcTree quickly when the
// queries are local, as the 26 neighbours of a cell and the probes of a segment
// are. The first query in an 8x8x8-cell block copies the block's 512 states out
// of the tree in one walk of its subtree; every later query in the block is an
// array read. Profiling (callgrind) showed the pointer chasing of
// per-query tree descents was ~60 % of a frontier update. The copies outlive a
// tree change if the caller patch()es every cell that changed (the mapper's
// change log lists them all), so a scan re-reads only the blocks it reaches
// first; else invalidate().
#include <cstdint>
#include <memory>
#include <vector>

#include <octomap/OcTree.h>

#include "map_core/block_index.hpp"
#include "map_core/keys.hpp"

namespace mcq::explorer {

// The paper's voxel state (Sec. 6, unnumbered): free if P^o < P_n, occupied if
// P^o > P_n, unknown if P^o = P_n. Read as OctoMap does: unknown = no node (never
// observed), occupied = above OctoMap's occupancy threshold (0.5, the prior), else free.
enum class CellState : std::uint8_t { Unknown = 0, Free = 1, Occupied = 2 };

class CellStateReader {
 public:
  explicit CellStateReader(const octomap::OcTree& tree);

  CellState state(const octomap::OcTreeKey& key) {
    return block(key)[map_core::indexInBlock(key)];
  }
  /// States of the 3x3x3 cells around key (index (dx+1)*9 + (dy+1)*3 + (dz+1));
  /// cells off the key range are Unknown.
  void neighbourhood(const octomap::OcTreeKey& key, CellState out[27]);
  /// True if key's 8^3 block holds no occupied cell (and, unless allow_unknown,
  /// no unknown one): every cell of it passes a clearance probe.
  bool blockClear(const octomap::OcTreeKey& key, bool allow_unknown) {
    block(key);
    return occupied_[last_slot_] == 0 && (allow_unknown || unknown_[last_slot_] == 0);
  }
  /// Cells a block spans per axis (blocks are aligned to multiples of it):
  /// the map core's blocks (map_core/keys.hpp).
  static constexpr unsigned kBlockEdge = map_core::kBlockEdge;
  /// The occupied cells of key's block as 8 words, word x & 7, bit (y & 7) << 3 |
  /// (z & 7) (inBlock's order); nullptr if it has none. A search for the occupied
  /// cells near a point reads them a row of z at a time, with no lookup or
  /// compare per cell. Valid until the next read of another block.
  const std::uint64_t* occupiedBits(const octomap::OcTreeKey& key) {
    block(key);
    return occupied_[last_slot_] == 0 ? nullptr : occupied_bits_[last_slot_].w;
  }
  /// Cell index inside a block: x major, z minor (neighbourhood order).
  static std::size_t inBlock(unsigned x, unsigned y, unsigned z) { return map_core::indexInBlock(x, y, z); }
  /// Forget the cached blocks (after a tree change not given cell by cell).
  void invalidate();
  /// The cells of one insertion's change log changed in the tree, each to the
  /// state logged with it (an insertion updates each cell once, so that is its
  /// state now: mapping::ChangedCell::occupied): set those whose block is
  /// cached. No tree descent (that was ~20 % of a frontier update: its node
  /// reads miss the cache). Any order.
  template <class It, class KeyOf, class OccupiedOf>
  void patch(It begin, It end, KeyOf key_of, OccupiedOf occupied_of) {
    for (It it = begin; it != end; ++it) patchOne(key_of(*it), occupied_of(*it));
  }
  /// Blocks held; beyond kMaxBlocks (16 MB of states) the cache starts afresh.
  std::size_t blocksCached() const { return index_.slots(); }
  static constexpr std::size_t kMaxBlocks = 32768;
  const octomap::OcTree& tree() const { return tree_; }
  /// Blocks copied out of the tree so far (for benchmarks).
  std::size_t blocksFilled() const { return fills_; }

 private:
  static constexpr unsigned kBlockBits = map_core::kBlockBits;  // 8 cells a side (4 and 16 measured no better)
  static constexpr unsigned kEdge = map_core::kBlockEdge;
  static constexpr unsigned kMask = map_core::kBlockMask;
  static constexpr std::size_t kBlockCells = map_core::kBlockCells;
  // Blocks live in chunks that never move, so a pointer to a block stays valid
  // until invalidate() (a neighbourhood holds up to 8 at once).
  static constexpr std::size_t kChunkBlocks = 64;
  CellState* slotData(std::uint32_t slot) {
    return chunks_[slot / kChunkBlocks].get() + (slot % kChunkBlocks) * kBlockCells;
  }
  /// The block's states, copied out of the tree on first use (valid until invalidate()).
  const CellState* block(const octomap::OcTreeKey& key) {
    const std::uint64_t bk = map_core::blockKey(key);
    if (bk == last_key_) return last_block_;  // last_slot_ is its slot
    return lookup(bk, key);
  }
  const CellState* lookup(std::uint64_t bk, const octomap::OcTreeKey& key);
  void neighbourhoodAcross(const octomap::OcTreeKey& key, CellState out[27]);
  void neighbourhoodAtKeyLimit(const octomap::OcTreeKey& key, CellState out[27]);
  void fill(CellState* out, const octomap::OcTreeKey& base);
  void patchOne(const octomap::OcTreeKey& key, bool occupied);
  void fillRecurs(CellState* out, const octomap::OcTreeNode* node, unsigned depth,
                  unsigned x0, unsigned y0, unsigned z0);
  static void fillBox(CellState* out, CellState s, unsigned x0, unsigned y0, unsigned z0,
                      unsigned size);

  const octomap::OcTree& tree_;
  map_core::BlockIndex<> index_;      // block key -> slot (slots since the last invalidate())
  std::vector<std::unique_ptr<CellState[]>> chunks_;  // kChunkBlocks blocks each, reused
  std::uint64_t last_key_ = ~0ull;    // the block of the previous query
  const CellState* last_block_ = nullptr;
  std::uint32_t last_slot_ = 0;
  // Per slot: occupied and unknown cells of the block (kept through patches).
  std::vector<std::uint16_t> occupied_, unknown_;
  struct OccupiedMask {
    std::uint64_t w[8];
  };
  std::vector<OccupiedMask> occupied_bits_;  // per slot (kept through patches)
  std::size_t fills_ = 0;
};

}  // namespace mcq::explorer
