#include "explorer/cell_state.hpp"

#include <algorithm>

namespace mcq::explorer {

CellStateReader::CellStateReader(const octomap::OcTree& tree) : tree_(tree) {}

void CellStateReader::invalidate() {
  index_.clear();  // the chunks are kept and reused
  last_key_ = ~0ull;
  last_block_ = nullptr;
}

const CellState* CellStateReader::lookup(std::uint64_t bk, const octomap::OcTreeKey& key) {
  if (const std::uint32_t* slot = index_.find(bk)) {
    last_key_ = bk;
    last_slot_ = *slot;
    last_block_ = slotData(*slot);
    return last_block_;
  }
  // Bounded memory: start afresh. Callers that hold block pointers make room
  // first (neighbourhoodAcross), so none is held here.
  if (index_.slots() >= kMaxBlocks) invalidate();
  bool added = false;
  const std::uint32_t slot = index_.insert(bk, added);  // new: the next slot (no erasures)
  if (slot / kChunkBlocks >= chunks_.size())
    chunks_.push_back(std::make_unique<CellState[]>(kChunkBlocks * kBlockCells));
  ++fills_;
  CellState* data = slotData(slot);
  std::fill(data, data + kBlockCells, CellState::Unknown);
  const octomap::OcTreeKey base(static_cast<octomap::key_type>(key[0] & ~kMask),
                                static_cast<octomap::key_type>(key[1] & ~kMask),
                                static_cast<octomap::key_type>(key[2] & ~kMask));
  fill(data, base);
  if (occupied_.size() <= slot) {
    occupied_.resize(slot + 1);
    unknown_.resize(slot + 1);
    occupied_bits_.resize(slot + 1);
  }
  std::uint16_t occ = 0, unk = 0;
  OccupiedMask& bits = occupied_bits_[slot];
  for (std::size_t w = 0; w < kBlockCells / 64; ++w) {
    std::uint64_t m = 0;
    for (std::size_t i = 0; i < 64; ++i) {
      m |= static_cast<std::uint64_t>(data[64 * w + i] == CellState::Occupied) << i;
      unk = static_cast<std::uint16_t>(unk + (data[64 * w + i] == CellState::Unknown));
    }
    bits.w[w] = m;
    occ = static_cast<std::uint16_t>(occ + __builtin_popcountll(m));
  }
  occupied_[slot] = occ;
  unknown_[slot] = unk;
  last_key_ = bk;
  last_slot_ = slot;
  last_block_ = data;
  return data;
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

void CellStateReader::patchOne(const octomap::OcTreeKey& key, bool occupied) {
  const std::uint32_t* found = index_.find(map_core::blockKey(key));
  if (found == nullptr) return;
  const std::uint32_t slot = *found;
  const CellState st = occupied ? CellState::Occupied : CellState::Free;  // logged cells are known
  const std::size_t i = map_core::indexInBlock(key);
  CellState& cell = slotData(slot)[i];
  std::uint64_t& word = occupied_bits_[slot].w[i >> 6];
  word = (word & ~(std::uint64_t{1} << (i & 63u))) |
         (static_cast<std::uint64_t>(st == CellState::Occupied) << (i & 63u));
  const auto count = [&](CellState s, int by) {
    if (s == CellState::Occupied) occupied_[slot] = static_cast<std::uint16_t>(occupied_[slot] + by);
    if (s == CellState::Unknown) unknown_[slot] = static_cast<std::uint16_t>(unknown_[slot] + by);
  };
  count(cell, -1);
  count(st, +1);
  cell = st;
}

void CellStateReader::neighbourhood(const octomap::OcTreeKey& key, CellState out[27]) {
  const unsigned lx = key[0] & kMask, ly = key[1] & kMask, lz = key[2] & kMask;
  if (lx - 1u < kEdge - 2u && ly - 1u < kEdge - 2u && lz - 1u < kEdge - 2u) {
    // The 3x3x3 cells lie in the key's own block.
    const CellState* b = block(key) + inBlock(lx, ly, lz);
    constexpr int sx = static_cast<int>(kEdge * kEdge), sy = static_cast<int>(kEdge);
    int i = 0;
    for (int dx = -sx; dx <= sx; dx += sx)
      for (int dy = -sy; dy <= sy; dy += sy) {
        const CellState* row = b + dx + dy;
        out[i++] = row[-1];
        out[i++] = row[0];
        out[i++] = row[1];
      }
    return;
  }
  neighbourhoodAcross(key, out);
}

void CellStateReader::neighbourhoodAcross(const octomap::OcTreeKey& key, CellState out[27]) {
  if (key[0] == 0 || key[1] == 0 || key[2] == 0 || key[0] == 0xFFFF || key[1] == 0xFFFF ||
      key[2] == 0xFFFF) {
    neighbourhoodAtKeyLimit(key, out);
    return;
  }
  // Up to 2 blocks an axis: the one of key - 1 and the next. Make room first so
  // that no block met below starts the cache afresh while others are held.
  if (index_.slots() + 8 > kMaxBlocks) invalidate();
  unsigned sel[3][3], loc[3][3], nblk[3];
  for (int a = 0; a < 3; ++a) {
    const unsigned lo = key[a] - 1u;
    for (unsigned j = 0; j < 3; ++j) {
      sel[a][j] = ((lo + j) >> kBlockBits) - (lo >> kBlockBits);
      loc[a][j] = (lo + j) & kMask;
    }
    nblk[a] = sel[a][2] + 1u;
  }
  const CellState* blk[8];
  for (unsigned bx = 0; bx < nblk[0]; ++bx)
    for (unsigned by = 0; by < nblk[1]; ++by)
      for (unsigned bz = 0; bz < nblk[2]; ++bz)
        blk[bx | (by << 1) | (bz << 2)] = block(octomap::OcTreeKey(
            static_cast<octomap::key_type>(key[0] - 1u + bx * kEdge),
            static_cast<octomap::key_type>(key[1] - 1u + by * kEdge),
            static_cast<octomap::key_type>(key[2] - 1u + bz * kEdge)));
  int i = 0;
  for (unsigned jx = 0; jx < 3; ++jx)
    for (unsigned jy = 0; jy < 3; ++jy) {
      const unsigned b = sel[0][jx] | (sel[1][jy] << 1);
      const std::size_t row = inBlock(loc[0][jx], loc[1][jy], 0);
      for (unsigned jz = 0; jz < 3; ++jz) out[i++] = blk[b | (sel[2][jz] << 2)][row | loc[2][jz]];
    }
}

void CellStateReader::neighbourhoodAtKeyLimit(const octomap::OcTreeKey& key, CellState out[27]) {
  // At the edge of the key range: neighbours off the range are unknown.
  int i = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz, ++i) {
        const int x = key[0] + dx, y = key[1] + dy, z = key[2] + dz;
        out[i] = (x < 0 || y < 0 || z < 0 || x > 0xFFFF || y > 0xFFFF || z > 0xFFFF)
                     ? CellState::Unknown
                     : state(octomap::OcTreeKey(static_cast<octomap::key_type>(x),
                                                static_cast<octomap::key_type>(y),
                                                static_cast<octomap::key_type>(z)));
      }
}

}  // namespace mcq::explorer
