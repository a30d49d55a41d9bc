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
  // nodeHasChildren scans all 8 child pointers; it is only needed to tell a pruned
  // leaf from a missing child once nodeChildExists said no.
  if (s.block != block) {
    // Walk from the root to the block's node (or to a pruned leaf / missing child).
    s.block = block;
    s.node = tree_.getRoot();
    s.depth = 0;
    while (s.node != nullptr && s.depth < block_depth) {
      const unsigned idx =
          octomap::computeChildIdx(key, static_cast<int>(max_depth - 1 - s.depth));
      if (tree_.nodeChildExists(s.node, idx)) {
        s.node = tree_.getNodeChild(s.node, idx);
        ++s.depth;
        continue;
      }
      if (tree_.nodeHasChildren(s.node)) s.node = nullptr;  // else: pruned leaf
      break;
    }
  }
  const octomap::OcTreeNode* n = s.node;
  unsigned depth = s.depth;
  if (n == nullptr) return CellState::Unknown;
  while (depth < max_depth) {
    const unsigned idx = octomap::computeChildIdx(key, static_cast<int>(max_depth - 1 - depth));
    if (tree_.nodeChildExists(n, idx)) {
      n = tree_.getNodeChild(n, idx);
      ++depth;
      continue;
    }
    if (tree_.nodeHasChildren(n)) return CellState::Unknown;
    break;  // a childless node above max depth is a pruned block: its value holds
  }
  return tree_.isNodeOccupied(n) ? CellState::Occupied : CellState::Free;
}

const octomap::OcTreeNode* CellStateReader::parentNode(const octomap::OcTreeKey& key,
                                                       unsigned& depth_out) {
  const unsigned max_depth = tree_.getTreeDepth();
  const unsigned block_depth = max_depth - kBlockLevels;
  const std::uint64_t block = (static_cast<std::uint64_t>(key[0] >> kBlockLevels)) |
                              (static_cast<std::uint64_t>(key[1] >> kBlockLevels) << 16) |
                              (static_cast<std::uint64_t>(key[2] >> kBlockLevels) << 32);
  Slot& s = slots_[(block * 0x9E3779B97F4A7C15ull) >> 52];
  if (s.block != block) {
    s.block = block;
    s.node = tree_.getRoot();
    s.depth = 0;
    while (s.node != nullptr && s.depth < block_depth) {
      const unsigned idx =
          octomap::computeChildIdx(key, static_cast<int>(max_depth - 1 - s.depth));
      if (tree_.nodeChildExists(s.node, idx)) {
        s.node = tree_.getNodeChild(s.node, idx);
        ++s.depth;
        continue;
      }
      if (tree_.nodeHasChildren(s.node)) s.node = nullptr;
      break;
    }
  }
  const octomap::OcTreeNode* n = s.node;
  unsigned depth = s.depth;
  if (n == nullptr) return nullptr;
  while (depth < max_depth - 1) {
    const unsigned idx = octomap::computeChildIdx(key, static_cast<int>(max_depth - 1 - depth));
    if (tree_.nodeChildExists(n, idx)) {
      n = tree_.getNodeChild(n, idx);
      ++depth;
      continue;
    }
    if (tree_.nodeHasChildren(n)) return nullptr;
    break;
  }
  depth_out = depth;
  return n;
}

void CellStateReader::neighbourhood(const octomap::OcTreeKey& key, CellState out[27]) {
  const unsigned max_depth = tree_.getTreeDepth();
  for (int i = 0; i < 27; ++i) out[i] = CellState::Unknown;
  // Parent blocks (2 cells a side) covering key-1 .. key+1 on each axis.
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = (static_cast<int>(key[a]) - 1) >> 1;
    hi[a] = (static_cast<int>(key[a]) + 1) >> 1;
  }
  for (int bx = lo[0]; bx <= hi[0]; ++bx)
    for (int by = lo[1]; by <= hi[1]; ++by)
      for (int bz = lo[2]; bz <= hi[2]; ++bz) {
        if (bx < 0 || by < 0 || bz < 0 || bx > 32767 || by > 32767 || bz > 32767) continue;
        const octomap::OcTreeKey base(static_cast<octomap::key_type>(bx << 1),
                                      static_cast<octomap::key_type>(by << 1),
                                      static_cast<octomap::key_type>(bz << 1));
        unsigned depth = 0;
        const octomap::OcTreeNode* p = parentNode(base, depth);
        if (p == nullptr) continue;  // all unknown
        const bool pruned = depth < max_depth - 1 || !tree_.nodeHasChildren(p);
        const CellState whole =
            tree_.isNodeOccupied(p) ? CellState::Occupied : CellState::Free;
        for (int c = 0; c < 8; ++c) {
          const int x = (bx << 1) + (c & 1), y = (by << 1) + ((c >> 1) & 1),
                    z = (bz << 1) + ((c >> 2) & 1);
          const int dx = x - key[0], dy = y - key[1], dz = z - key[2];
          if (dx < -1 || dx > 1 || dy < -1 || dy > 1 || dz < -1 || dz > 1) continue;
          CellState st = CellState::Unknown;
          if (pruned) {
            st = whole;
          } else if (tree_.nodeChildExists(p, static_cast<unsigned>(c))) {
            st = tree_.isNodeOccupied(tree_.getNodeChild(p, static_cast<unsigned>(c)))
                     ? CellState::Occupied
                     : CellState::Free;
          }
          out[(dx + 1) * 9 + (dy + 1) * 3 + (dz + 1)] = st;
        }
      }
}

}  // namespace mcq::explorer
