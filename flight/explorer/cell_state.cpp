#include "explorer/cell_state.hpp"

#include <algorithm>

namespace mcq::explorer {

namespace {
std::uint64_t blockKeyOf(const octomap::OcTreeKey& k, unsigned bits) {
  return static_cast<std::uint64_t>(k[0] >> bits) | (static_cast<std::uint64_t>(k[1] >> bits) << 16) |
         (static_cast<std::uint64_t>(k[2] >> bits) << 32);
}
}  // namespace

CellStateReader::CellStateReader(const octomap::OcTree& tree) : tree_(tree) {}

void CellStateReader::invalidate() {
  index_.clear();
  blocks_.clear();
  last_key_ = ~0ull;
}

const CellState* CellStateReader::block(const octomap::OcTreeKey& key) {
  const std::uint64_t bk = blockKeyOf(key, kBlockBits);
  if (bk == last_key_) return blocks_.data() + last_offset_;
  bool inserted = false;
  std::uint32_t& slot = index_.emplace(bk, 0, inserted);
  if (inserted && blocks_.size() >= kMaxBlocks * kBlockCells) {
    invalidate();  // bounded memory: start afresh (no pointer into blocks_ is held)
    return block(key);
  }
  if (inserted) {
    ++fills_;
    slot = static_cast<std::uint32_t>(blocks_.size() / kBlockCells);
    blocks_.resize(blocks_.size() + kBlockCells, CellState::Unknown);
    const octomap::OcTreeKey base(static_cast<octomap::key_type>(key[0] & ~kMask),
                                  static_cast<octomap::key_type>(key[1] & ~kMask),
                                  static_cast<octomap::key_type>(key[2] & ~kMask));
    fill(blocks_.data() + static_cast<std::size_t>(slot) * kBlockCells, base);
  }
  last_key_ = bk;
  last_offset_ = static_cast<std::size_t>(slot) * kBlockCells;
  return blocks_.data() + last_offset_;
}

void CellStateReader::fillBox(CellState* out, CellState s, unsigned x0, unsigned y0, unsigned z0,
                              unsigned size) {
  for (unsigned x = x0; x < x0 + size; ++x)
    for (unsigned y = y0; y < y0 + size; ++y)
      for (unsigned z = z0; z < z0 + size; ++z) out[inBlock(x, y, z)] = s;
}

void CellStateReader::fill(CellState* out, const octomap::OcTreeKey& base) {
  // Descend to the block's node (8 cells a side); a missing child is unknown
  // space, a childless node above it a pruned block whose value holds for all.
  const unsigned max_depth = tree_.getTreeDepth();
  const unsigned block_depth = max_depth - kBlockBits;
  const octomap::OcTreeNode* n = tree_.getRoot();
  if (n == nullptr) return;
  for (unsigned depth = 0; depth < block_depth; ++depth) {
    const unsigned idx = octomap::computeChildIdx(base, static_cast<int>(max_depth - 1 - depth));
    if (tree_.nodeChildExists(n, idx)) {
      n = tree_.getNodeChild(n, idx);
      continue;
    }
    if (!tree_.nodeHasChildren(n))
      fillBox(out, tree_.isNodeOccupied(n) ? CellState::Occupied : CellState::Free, 0, 0, 0, kEdge);
    return;
  }
  fillRecurs(out, n, block_depth, 0, 0, 0);
}

void CellStateReader::fillRecurs(CellState* out, const octomap::OcTreeNode* node, unsigned depth,
                                 unsigned x0, unsigned y0, unsigned z0) {
  const unsigned max_depth = tree_.getTreeDepth();
  const CellState own = tree_.isNodeOccupied(node) ? CellState::Occupied : CellState::Free;
  if (depth == max_depth) {
    out[inBlock(x0, y0, z0)] = own;
    return;
  }
  const unsigned half = 1u << (max_depth - depth - 1);
  if (!tree_.nodeHasChildren(node)) {  // pruned: 8 equal children merged
    fillBox(out, own, x0, y0, z0, 2 * half);
    return;
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree_.nodeChildExists(node, i)) continue;  // unknown: stays 0
    // Child index bits: x = 1, y = 2, z = 4 (octomap::computeChildIdx).
    fillRecurs(out, tree_.getNodeChild(node, i), depth + 1, x0 + ((i & 1) ? half : 0),
               y0 + ((i & 2) ? half : 0), z0 + ((i & 4) ? half : 0));
  }
}

void CellStateReader::patchOne(const octomap::OcTreeKey& key) {
  const std::uint32_t* slot = index_.find(blockKeyOf(key, kBlockBits));
  if (slot == nullptr) return;
  const unsigned max_depth = tree_.getTreeDepth();
  // Levels shared with the previous key's descent: above the highest differing bit.
  unsigned depth = 0;
  if (path_[0] != nullptr && path_depth_ > 0) {
    const unsigned diff = static_cast<unsigned>((key[0] ^ path_key_[0]) | (key[1] ^ path_key_[1]) |
                                                (key[2] ^ path_key_[2]));
    unsigned h = 0;  // number of low bits that may differ
    for (unsigned d = diff; d != 0; d >>= 1) ++h;
    depth = std::min(path_depth_, max_depth - std::min(h, max_depth));
  }
  path_key_ = key;
  const octomap::OcTreeNode* n = path_[depth];
  CellState st = CellState::Unknown;
  if (n != nullptr) {
    while (true) {
      if (depth == max_depth) {
        st = tree_.isNodeOccupied(n) ? CellState::Occupied : CellState::Free;
        break;
      }
      const unsigned idx = octomap::computeChildIdx(key, static_cast<int>(max_depth - 1 - depth));
      if (tree_.nodeChildExists(n, idx)) {
        n = tree_.getNodeChild(n, idx);
        path_[++depth] = n;
        continue;
      }
      // A childless inner node is a pruned block; else the cell is unknown.
      if (!tree_.nodeHasChildren(n))
        st = tree_.isNodeOccupied(n) ? CellState::Occupied : CellState::Free;
      break;
    }
  }
  path_depth_ = depth;
  blocks_[static_cast<std::size_t>(*slot) * kBlockCells +
          inBlock(key[0] & kMask, key[1] & kMask, key[2] & kMask)] = st;
}

CellState CellStateReader::state(const octomap::OcTreeKey& key) {
  return block(key)[inBlock(key[0] & kMask, key[1] & kMask, key[2] & kMask)];
}

void CellStateReader::neighbourhood(const octomap::OcTreeKey& key, CellState out[27]) {
  const unsigned lx = key[0] & kMask, ly = key[1] & kMask, lz = key[2] & kMask;
  if (lx - 1u < kEdge - 2u && ly - 1u < kEdge - 2u && lz - 1u < kEdge - 2u) {
    // The 3x3x3 cells lie in the key's own block.
    const CellState* b = block(key) + inBlock(lx, ly, lz);
    int i = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) out[i++] = b[dx * static_cast<int>(kEdge * kEdge) + dy * static_cast<int>(kEdge) + dz];
    return;
  }
  // Across block borders: at most 2 blocks an axis (bit a of a block's number:
  // the upper one on axis a). Find each block once, by offset (block() may move
  // blocks_), then read the cells.
  bool ok[3][3];
  int sel[3][3];
  unsigned loc[3][3];
  for (int a = 0; a < 3; ++a) {
    const int lo = (static_cast<int>(key[a]) - 1) >> kBlockBits;
    for (int j = 0; j < 3; ++j) {
      const int c = static_cast<int>(key[a]) + j - 1;
      ok[a][j] = c >= 0 && c <= 65535;
      sel[a][j] = ok[a][j] ? (c >> kBlockBits) - lo : 0;
      loc[a][j] = static_cast<unsigned>(c) & kMask;
    }
  }
  std::size_t offset[8];
  bool have[8] = {};
  for (int jx = 0; jx < 3; ++jx)
    for (int jy = 0; jy < 3; ++jy)
      for (int jz = 0; jz < 3; ++jz) {
        if (!ok[0][jx] || !ok[1][jy] || !ok[2][jz]) continue;
        const int b = sel[0][jx] | (sel[1][jy] << 1) | (sel[2][jz] << 2);
        if (have[b]) continue;
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(key[0] + jx - 1),
                                   static_cast<octomap::key_type>(key[1] + jy - 1),
                                   static_cast<octomap::key_type>(key[2] + jz - 1));
        offset[b] = static_cast<std::size_t>(block(k) - blocks_.data());
        have[b] = true;
      }
  const CellState* data = blocks_.data();
  int i = 0;
  for (int jx = 0; jx < 3; ++jx)
    for (int jy = 0; jy < 3; ++jy)
      for (int jz = 0; jz < 3; ++jz, ++i) {
        if (!ok[0][jx] || !ok[1][jy] || !ok[2][jz]) {
          out[i] = CellState::Unknown;
          continue;
        }
        const int b = sel[0][jx] | (sel[1][jy] << 1) | (sel[2][jz] << 2);
        out[i] = data[offset[b] + inBlock(loc[0][jx], loc[1][jy], loc[2][jz])];
      }
}

}  // namespace mcq::explorer
