#include "explorer/cell_state.hpp"

namespace mcq::explorer {

CellStateReader::CellStateReader(const octomap::OcTree& tree) : tree_(tree) {}

void CellStateReader::invalidate() { slots_.fill(Slot{}); }

CellState CellStateReader::state(const octomap::OcTreeKey& key) {
  const unsigned max_depth = tree_.getTreeDepth();
  const unsigned block_depth = max_depth - kBlockLevels;
  const std::uint64_t block = (static_cast<std::uint64_t>(key[0] >> kBlockLevels)) |
                              (static_cast<std::uint64_t>(key[1] >> kBlockLevels) << 16) |
                              (static_cast<std::uint64_t>(key[2] >> kBlockLevels) << 32);
  Slot& s = slots_[(block * 0x9E3779B97F4A7C15ull) >> 52];
  if (s.block != block) {
    // Walk from the root to the block's node (or to a pruned leaf / missing child).
    s.block = block;
    s.node = tree_.getRoot();
    s.depth = 0;
    while (s.node != nullptr && s.depth < block_depth && tree_.nodeHasChildren(s.node)) {
      const unsigned idx = octomap::computeChildIdx(key, static_cast<int>(max_depth - 1 - s.depth));
      if (!tree_.nodeChildExists(s.node, idx)) {
        s.node = nullptr;
        break;
      }
      s.node = tree_.getNodeChild(s.node, idx);
      ++s.depth;
    }
  }
  const octomap::OcTreeNode* n = s.node;
  unsigned depth = s.depth;
  if (n == nullptr) return CellState::Unknown;
  while (depth < max_depth && tree_.nodeHasChildren(n)) {
    const unsigned idx = octomap::computeChildIdx(key, static_cast<int>(max_depth - 1 - depth));
    if (!tree_.nodeChildExists(n, idx)) return CellState::Unknown;
    n = tree_.getNodeChild(n, idx);
    ++depth;
  }
  // A childless node above max depth is a pruned block: its value holds for the cell.
  return tree_.isNodeOccupied(n) ? CellState::Occupied : CellState::Free;
}

}  // namespace mcq::explorer
