#pragma once
// Reading cell states (unknown / free / occupied) from an OcTree quickly when the
// queries are local, as the 26 neighbours of a cell are: the reader remembers the
// tree node of recently used 8x8x8 blocks and descends only the last 3 levels.
#include <array>
#include <cstdint>

#include <octomap/OcTree.h>

namespace mcq::explorer {

enum class CellState : std::uint8_t { Unknown, Free, Occupied };

class CellStateReader {
 public:
  explicit CellStateReader(const octomap::OcTree& tree);

  CellState state(const octomap::OcTreeKey& key);
  /// States of the 3x3x3 cells around key (index (dx+1)*9 + (dy+1)*3 + (dz+1)),
  /// read from the at most 8 parent nodes of 2x2x2 cells that cover them: about a
  /// quarter of the pointer chasing of 27 single lookups.
  void neighbourhood(const octomap::OcTreeKey& key, CellState out[27]);
  /// Forget cached nodes (call after the tree changed).
  void invalidate();
  const octomap::OcTree& tree() const { return tree_; }

 private:
  static constexpr unsigned kBlockLevels = 3;  // cached nodes sit 3 levels above leaves
  static constexpr std::size_t kSlots = 4096;
  struct Slot {
    std::uint64_t block = ~0ull;               // packed key of the block (key >> 3)
    const octomap::OcTreeNode* node = nullptr; // deepest node found on the way down
    unsigned depth = 0;                        // its depth
  };
  /// Node at depth max-1 holding key (2x2x2 cells); or a pruned leaf above it
  /// (depth_out < max-1); nullptr if unknown.
  const octomap::OcTreeNode* parentNode(const octomap::OcTreeKey& key, unsigned& depth_out);
  const octomap::OcTree& tree_;
  std::array<Slot, kSlots> slots_;
};

}  // namespace mcq::explorer
