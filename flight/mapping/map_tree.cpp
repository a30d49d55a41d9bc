#include "mapping/map_tree.hpp"

#include <algorithm>
#include <cassert>
#include <limits>
#include <new>

#include <boost/pool/pool.hpp>

#include "map_core/keys.hpp"

namespace mcq::mapping {

namespace {
// Depth of the node whose subtree is one brick (16^3 cells).
constexpr unsigned kBrickDepth = 16u - ScanBricks::kLevels;

// OR of the bits [bit0, bit0 + n) of a bitmap (n = 8^k, a whole subtree).
std::uint64_t rangeBits(const std::uint64_t* w, unsigned bit0, unsigned n) {
  if (n >= 64) {
    std::uint64_t any = 0;
    for (unsigned i = bit0 >> 6, e = (bit0 + n) >> 6; i < e; ++i) any |= w[i];
    return any;
  }
  return (w[bit0 >> 6] >> (bit0 & 63u)) & ((1ull << n) - 1u);
}

// Which of the eight children of the node holding the bits [bit0, bit0 + n) of a brick
// (n = 8^k >= 64) have a bit set in free or occupied: bit i of the result for child i.
// One pass over the node's words instead of two range ORs per child.
unsigned childMask(const std::uint64_t* free, const std::uint64_t* occ, unsigned bit0,
                   unsigned n) {
  const unsigned w0 = bit0 >> 6;
  if (n == 64) {
    // Child i is byte i of one word: the high bit of each byte of
    // ((x & 0x7F..) + 0x7F..) | x is set when the byte is non-zero.
    const std::uint64_t x = free[w0] | occ[w0];
    constexpr std::uint64_t k7F = 0x7F7F7F7F7F7F7F7Full;
    const std::uint64_t hi = (((x & k7F) + k7F) | x) & ~k7F;
    return static_cast<unsigned>((hi * 0x0002040810204081ull) >> 56);  // gather the 8 bits
  }
  const unsigned words = n >> 9;  // per child: n / 8 bits, n / 512 words
  unsigned mask = 0;
  for (unsigned c = 0; c < 8; ++c) {
    std::uint64_t any = 0;
    for (unsigned i = w0 + c * words, e = i + words; i < e; ++i) any |= free[i] | occ[i];
    mask |= static_cast<unsigned>(any != 0) << c;
  }
  return mask;
}

// True when every bit of [bit0, bit0 + n) is set (n = 8^k >= 8).
bool rangeFull(const std::uint64_t* w, unsigned bit0, unsigned n) {
  if (n >= 64) {
    for (unsigned i = bit0 >> 6, e = (bit0 + n) >> 6; i < e; ++i)
      if (w[i] != ~0ull) return false;
    return true;
  }
  const std::uint64_t m = (1ull << n) - 1u;
  return ((w[bit0 >> 6] >> (bit0 & 63u)) & m) == m;
}

// Packed key offset (x | y << 16 | z << 32) of each cell bit inside a brick, so that a
// cell's key is its brick's base key plus a table entry instead of a Morton decode.
struct LocalKeys {
  std::uint64_t packed[ScanBricks::kCells];
  LocalKeys() {
    for (unsigned bit = 0; bit < ScanBricks::kCells; ++bit) packed[bit] = map_core::packKey(map_core::keyFromMorton(bit));
  }
};
const LocalKeys& localKeys() {
  static const LocalKeys table;
  return table;
}
// OcTreeDataNode::children is protected and only OcTreeBaseImpl is a friend; a
// pointer to the member formed through a derived class reaches it on any node.
struct ChildrenOf : octomap::OcTreeNode {
  static octomap::AbstractOcTreeNode** octomap::OcTreeDataNode<float>::*member() {
    return &ChildrenOf::children;
  }
};
// A node's child array. In a MapTree it exists exactly when the node has a child:
// newChild creates it with the first child, expand fills all eight, finishNode frees
// it with the children, and nothing removes a single child. So "has children" is one
// pointer test, not OctoMap's nodeHasChildren, which also reads the array (a cache
// miss per inner child in finishNode).
inline octomap::AbstractOcTreeNode** childArray(const octomap::OcTreeNode* node) {
  return node->*ChildrenOf::member();
}
inline bool hasChildren(const octomap::OcTreeNode* node) { return childArray(node) != nullptr; }
}  // namespace

// Nodes (16 bytes) and child arrays (8 pointers) from boost pools: O(1) allocation
// off a free list, pruned nodes return to it, everything goes back at once when the
// tree is destroyed. Nodes are placed in the order they are created (depth first),
// so siblings lie together, which the descent of later scans reads.
struct MapTree::Pools {
  // Blocks after the reserve hold kStep chunks (256 KB of nodes): the pool's pages
  // are touched when a block is added, so a fixed step keeps that cost per scan
  // small instead of doubling it with each block.
  static constexpr std::size_t kStep = 1u << 14;
  using Pool = boost::pool<boost::default_user_allocator_malloc_free>;
  Pool nodes, arrays;
  explicit Pools(std::size_t reserve_nodes)
      : nodes(sizeof(octomap::OcTreeNode), std::max(reserve_nodes, kStep), kStep),
        arrays(8 * sizeof(octomap::AbstractOcTreeNode*), std::max(reserve_nodes / 4, kStep), kStep) {
    if (reserve_nodes == 0) return;
    // One allocation adds the first block and threads its free list through every
    // chunk, which faults its pages in now rather than during a scan.
    for (Pool* p : {&nodes, &arrays}) {
      void* c = p->malloc();
      if (c == nullptr) throw std::bad_alloc();
      p->free(c);
      p->set_next_size(kStep);
    }
  }
};

MapTree::MapTree(double resolution_m, std::size_t reserve_nodes)
    : octomap::OcTree(resolution_m), pools_(std::make_unique<Pools>(reserve_nodes)) {
  // The change log of a first scan lists every new cell: room for as many as the
  // reserve, written once so that its pages are in too (clear() keeps the capacity).
  change_log_.resize(reserve_nodes);
  change_log_.clear();
}

MapTree::~MapTree() {
  // The pools free every node; OcTree's destructor must not delete them again.
  root = nullptr;
  tree_size = 0;
}

octomap::OcTreeNode* MapTree::newNode() {
  void* mem = pools_->nodes.malloc();
  if (mem == nullptr) throw std::bad_alloc();
  ++tree_size;
  return new (mem) octomap::OcTreeNode();
}

octomap::OcTreeNode* MapTree::newChild(octomap::OcTreeNode* node, unsigned idx) {
  // As OcTreeBaseImpl::createNodeChild, with pooled memory.
  octomap::AbstractOcTreeNode**& children = node->*ChildrenOf::member();
  if (children == nullptr) {
    void* mem = pools_->arrays.malloc();
    if (mem == nullptr) throw std::bad_alloc();
    children = static_cast<octomap::AbstractOcTreeNode**>(mem);
    std::fill(children, children + 8, nullptr);
  }
  octomap::OcTreeNode* child = newNode();
  children[idx] = child;
  return child;
}

void MapTree::expand(octomap::OcTreeNode* node) {
  // As OcTreeBaseImpl::expandNode: eight children holding the node's value.
  for (unsigned k = 0; k < 8; ++k) newChild(node, k)->copyData(*node);
}

// Asks for the existing children among mask before they are visited, so that their
// cache misses (nodes are scattered on the heap) overlap instead of queueing.
void MapTree::prefetchChildren(const octomap::OcTreeNode* node, unsigned mask) const {
  if (!hasChildren(node)) return;
  while (mask) {
    const unsigned idx = static_cast<unsigned>(__builtin_ctz(mask));
    mask &= mask - 1u;
    if (nodeChildExists(node, idx)) __builtin_prefetch(getNodeChild(node, idx));
  }
}

struct MapTree::BrickView {
  const std::uint64_t* free;
  const std::uint64_t* occupied;
  std::uint64_t base;  // Morton code of the brick's first cell
  std::uint64_t base_key;  // its packed key (map_core/keys.hpp)
  const std::uint64_t* local;  // localKeys().packed
};

MapTree::BatchStats MapTree::applyBricks(const ScanBricks& bricks) {
  BatchStats stats;
  const auto& list = bricks.sorted();
  if (list.empty()) return stats;
  assert(tree_depth == 16u);
  // A new leaf's log-odds after its one update (OctoMap's arithmetic and clamping).
  octomap::OcTreeNode probe;
  updateNodeLogOdds(&probe, prob_hit_log);
  fresh_hit_ = probe.getLogOdds();
  fresh_hit_clamped_ = fresh_hit_ >= clamping_thres_max;
  probe.setLogOdds(0.0f);
  updateNodeLogOdds(&probe, prob_miss_log);
  fresh_miss_ = probe.getLogOdds();
  fresh_miss_clamped_ = fresh_miss_ <= clamping_thres_min;
  bool created_root = false;
  if (root == nullptr) {
    root = newNode();
    created_root = true;
  }
  applyTop(root, created_root, 0, list.data(), list.data() + list.size(), bricks, stats);
  size_changed = true;
  return stats;
}

MapTree::BatchStats MapTree::applySortedUpdates(const std::vector<std::uint64_t>& codes) {
  code_bricks_.clear();
  for (std::uint64_t c : codes) {
    const octomap::OcTreeKey k = map_core::keyFromMorton(c & kMortonMask);
    if (c & kOccupiedBit)
      code_bricks_.setOccupied(k);
    else
      code_bricks_.setFree(k);
  }
  code_bricks_.finalize();
  dropClampedUpdates(code_bricks_);
  return applyBricks(code_bricks_);
}

void MapTree::clearChangeLog() {
  change_log_.clear();
  flipped_.clear();
}

bool MapTree::wouldChange(const octomap::OcTreeNode* node, bool any_free,
                          bool any_occupied) const {
  // Mirrors the early abort of OccupancyOcTreeBase::updateNode: a node clamped at
  // the bound an update pushes towards is not touched (and a pruned one not expanded).
  const float l = node->getLogOdds();
  return (any_occupied && l < clamping_thres_max) || (any_free && l > clamping_thres_min);
}

void MapTree::updateLeaf(octomap::OcTreeNode* leaf, bool just_created, std::uint64_t code,
                         std::uint64_t packed_key, BatchStats& stats) {
  // The paper's Bayes filter (Sec. 6, unnumbered: the odds update of a cell and
  // OctoMap's P(n | z_1:t)) in log-odds form with a 0.5 prior: l += log-odds of the
  // hit or miss, clamped.
  const float delta = (code & kOccupiedBit) ? prob_hit_log : prob_miss_log;
  const bool occ_before = isNodeOccupied(leaf);
  const float l_before = leaf->getLogOdds();
  updateNodeLogOdds(leaf, delta);
  ++stats.leaves_updated;
  // Keep clamped_ in step: the update moved the cell off one bound, maybe onto the other.
  const std::uint64_t morton = code & kMortonMask;
  const bool hit = code & kOccupiedBit;
  if (!just_created && (hit ? l_before <= clamping_thres_min : l_before >= clamping_thres_max))
    clamped_.clear(morton, !hit);
  if (hit ? leaf->getLogOdds() >= clamping_thres_max : leaf->getLogOdds() <= clamping_thres_min)
    clamped_.set(morton, hit);
  if (just_created) ++stats.leaves_created;
  const bool flipped = !just_created && occ_before != isNodeOccupied(leaf);
  if (!just_created && !flipped) return;
  const octomap::OcTreeKey key = map_core::unpackKey(packed_key);
  if (just_created || flipped_.insert(packed_key))
    change_log_.push_back(ChangedCell{key, just_created, isNodeOccupied(leaf)});
  if (!use_change_detection) return;
  // Same bookkeeping as OccupancyOcTreeBase::updateNodeRecurs.
  if (just_created) {
    changed_keys.insert(std::make_pair(key, true));
  } else if (occ_before != isNodeOccupied(leaf)) {
    auto it = changed_keys.find(key);
    if (it == changed_keys.end())
      changed_keys.insert(std::make_pair(key, false));
    else if (!it->second)
      changed_keys.erase(it);
  }
}

void MapTree::fillFresh(octomap::OcTreeNode* node, const BrickView& b, unsigned bit0,
                        unsigned n, bool occupied, BatchStats& stats) {
  // What updateLeaf does for each of the n new leaves, once for the block.
  updateNodeLogOdds(node, occupied ? prob_hit_log : prob_miss_log);
  stats.leaves_created += n;
  stats.leaves_updated += n;
  const float l = node->getLogOdds();
  const bool at_clamp = occupied ? l >= clamping_thres_max : l <= clamping_thres_min;
  const bool now_occupied = isNodeOccupied(node);
  for (unsigned i = bit0; i < bit0 + n; ++i) {
    if (at_clamp) clamped_.set(b.base | i, occupied);
    const octomap::OcTreeKey key = map_core::unpackKey(b.base_key + b.local[i]);
    change_log_.push_back(ChangedCell{key, true, now_occupied});
    if (use_change_detection) changed_keys.insert(std::make_pair(key, true));
  }
}

void MapTree::newLeaves(octomap::OcTreeNode* node, const BrickView& b, unsigned bit0,
                        unsigned mask, unsigned occ, BatchStats& stats) {
  // What newChild + updateLeaf + finishNode do for the children of a node created by
  // this scan, without their tests: each new leaf's log-odds is its one update from
  // 0 (fresh_hit_ / fresh_miss_, computed by updateNodeLogOdds in applyBricks), it
  // is newly known, and the node holds the largest of its children's log-odds. It
  // cannot be pruned: all eight children with one update would be a full range,
  // which applyInBrick made one leaf (fillFresh) before getting here.
  assert(mask != 0u && !(mask == 0xFFu && (occ == 0u || occ == 0xFFu)));
  void* mem = pools_->arrays.malloc();
  if (mem == nullptr) throw std::bad_alloc();
  auto** children = static_cast<octomap::AbstractOcTreeNode**>(mem);
  std::fill(children, children + 8, nullptr);
  node->*ChildrenOf::member() = children;
  unsigned count = 0;
  while (mask) {
    const unsigned idx = static_cast<unsigned>(__builtin_ctz(mask));
    mask &= mask - 1u;
    const bool o = (occ >> idx) & 1u;
    octomap::OcTreeNode* leaf = newNode();
    leaf->setLogOdds(o ? fresh_hit_ : fresh_miss_);
    children[idx] = leaf;
    ++count;
    if (o ? fresh_hit_clamped_ : fresh_miss_clamped_) clamped_.set(b.base | (bit0 + idx), o);
    const octomap::OcTreeKey key = map_core::unpackKey(b.base_key + b.local[bit0 + idx]);
    change_log_.push_back(ChangedCell{key, true, isNodeOccupied(leaf)});
    if (use_change_detection) changed_keys.insert(std::make_pair(key, true));
  }
  stats.leaves_created += count;
  stats.leaves_updated += count;
  node->setLogOdds(occ != 0u ? std::max(fresh_hit_, fresh_miss_) : fresh_miss_);
}

bool MapTree::applyTop(octomap::OcTreeNode* node, bool just_created, unsigned depth,
                       const ScanBricks::Entry* begin, const ScanBricks::Entry* end,
                       const ScanBricks& bricks, BatchStats& stats) {
  if (depth == kBrickDepth) {
    assert(end - begin == 1);  // bricks are unique
    const ScanBricks::Brick& b = bricks.brick(begin->slot);
    const std::uint64_t base = begin->code << (3 * ScanBricks::kSideBits);
    return applyInBrick(node, just_created, depth,
                        BrickView{b.free, b.occupied, base, map_core::packKey(map_core::keyFromMorton(base)),
                                  localKeys().packed},
                        0, stats);
  }
  if (!just_created && !hasChildren(node)) {
    // An existing childless inner node is a pruned block of identical leaves.
    bool any_free = false, any_occ = false;
    for (const ScanBricks::Entry* e = begin; e != end; ++e) {
      any_free |= e->has_free;
      any_occ |= e->has_occupied;
    }
    if (!wouldChange(node, any_free, any_occ)) return false;
    expand(node);
    just_created = true;  // for the return value: the subtree changed
  }
  // Brick codes hold 3 bits per level from depth 0 to kBrickDepth - 1.
  const unsigned shift = 3u * (kBrickDepth - 1u - depth);
  bool changed = just_created;
  const ScanBricks::Entry* it = begin;
  while (it != end) {
    const unsigned idx = static_cast<unsigned>((it->code >> shift) & 7u);
    const ScanBricks::Entry* group_end = it + 1;
    while (group_end != end && ((group_end->code >> shift) & 7u) == idx) ++group_end;
    bool created = false;
    if (!nodeChildExists(node, idx)) {
      newChild(node, idx);
      created = true;
    }
    changed |= applyTop(getNodeChild(node, idx), created, depth + 1, it, group_end, bricks, stats);
    it = group_end;
  }
  finishNode(node, changed);
  return changed;
}

void MapTree::finishNode(octomap::OcTreeNode* node, bool changed) {
  // As on updateNode's way up. A subtree where no leaf changed and no node was
  // created or expanded is as it was: its root is already pruned or up to date.
  if (!changed) return;
  // One pass over the children for both of updateNode's steps: pruneNode when all
  // eight are leaves of one value, else updateOccupancyChildren (the largest
  // log-odds of the existing children).
  octomap::AbstractOcTreeNode** children = node->*ChildrenOf::member();
  if (children == nullptr) return;
  float max_l = -std::numeric_limits<float>::max();
  bool collapsible = true;
  const auto* first = static_cast<const octomap::OcTreeNode*>(children[0]);
  for (unsigned i = 0; i < 8; ++i) {
    const auto* c = static_cast<const octomap::OcTreeNode*>(children[i]);
    if (c == nullptr) {
      collapsible = false;
      continue;
    }
    const float l = c->getLogOdds();
    if (l > max_l) max_l = l;
    if (collapsible && (hasChildren(c) || !(*c == *first))) collapsible = false;
  }
  if (collapsible) {
    node->copyData(*first);
    for (unsigned i = 0; i < 8; ++i) {
      auto* c = static_cast<octomap::OcTreeNode*>(children[i]);
      c->~OcTreeNode();
      pools_->nodes.free(c);
    }
    tree_size -= 8;
    pools_->arrays.free(children);
    node->*ChildrenOf::member() = nullptr;
    return;
  }
  node->setLogOdds(max_l);
}

bool MapTree::applyInBrick(octomap::OcTreeNode* node, bool just_created, unsigned depth,
                           const BrickView& b, unsigned bit0, BatchStats& stats) {
  // The node's cells are the bits [bit0, bit0 + n) of the brick, its children
  // eight consecutive ranges of n / 8.
  const unsigned n = 1u << (3u * (tree_depth - depth));
  const bool fresh = just_created;  // created by this scan (not expanded below)
  if (just_created) {
    // A new node whose every cell gets the same update ends, after updateNode's
    // prune on the way up, as one leaf holding that update: make that leaf directly
    // instead of n leaves that pruning would delete again (near the sensor of a scan
    // into unmapped space most new cells are in such blocks).
    const bool all_free = rangeFull(b.free, bit0, n);
    if (all_free || rangeFull(b.occupied, bit0, n)) {
      fillFresh(node, b, bit0, n, !all_free, stats);
      return true;
    }
  } else if (!hasChildren(node)) {
    if (!wouldChange(node, rangeBits(b.free, bit0, n) != 0, rangeBits(b.occupied, bit0, n) != 0))
      return false;
    expand(node);
    just_created = true;  // for the return value: the subtree changed
  }
  bool changed = just_created;
  if (n == 8) {  // children are leaves: one bit each
    const unsigned w = bit0 >> 6, s = bit0 & 63u;
    const unsigned occ = static_cast<unsigned>((b.occupied[w] >> s) & 0xFFu);
    unsigned mask = static_cast<unsigned>(((b.free[w] | b.occupied[w]) >> s) & 0xFFu);
    if (fresh) {  // every child is new (a uniform full node went to fillFresh)
      newLeaves(node, b, bit0, mask, occ, stats);
      return true;
    }
    // An inner node holds the largest log-odds of its children: at the lower bound,
    // every existing child is clamped free and a miss leaves it as it is, so the
    // leaves need not be read (they are the cache misses of a steady-state scan).
    const bool all_clamped_free = !just_created && node->getLogOdds() <= clamping_thres_min;
    // finishNode reads all eight children when something changed, so ask for all of
    // them (siblings mostly share a cache line or two); none when every update is a
    // miss on a clamped-free node, which is skipped without reading a leaf.
    prefetchChildren(node, all_clamped_free && (mask & occ) == 0u ? 0u : 0xFFu);
    while (mask) {
      const unsigned idx = static_cast<unsigned>(__builtin_ctz(mask));
      mask &= mask - 1u;
      const bool o = (occ >> idx) & 1u;
      bool created = false;
      if (!nodeChildExists(node, idx)) {
        newChild(node, idx);
        created = true;
      } else if (all_clamped_free && !o) {
        continue;
      }
      octomap::OcTreeNode* leaf = getNodeChild(node, idx);
      if (!created && !wouldChange(leaf, !o, o)) continue;
      updateLeaf(leaf, created, (b.base | (bit0 + idx)) | (o ? kOccupiedBit : 0u),
                 b.base_key + b.local[bit0 + idx], stats);
      changed = true;
    }
    finishNode(node, changed);
    return changed;
  }
  const unsigned cn = n / 8u;
  unsigned mask = childMask(b.free, b.occupied, bit0, n);
  prefetchChildren(node, 0xFFu);  // all: finishNode reads them
  while (mask) {
    const unsigned idx = static_cast<unsigned>(__builtin_ctz(mask));
    mask &= mask - 1u;
    bool created = false;
    if (!nodeChildExists(node, idx)) {
      newChild(node, idx);
      created = true;
    } else if (mask != 0u) {
      // The next child's array is the next dependent miss: ask for it while this
      // child's subtree is walked (its node was prefetched above).
      const unsigned next = static_cast<unsigned>(__builtin_ctz(mask));
      if (nodeChildExists(node, next))
        if (const auto* arr = childArray(getNodeChild(node, next))) __builtin_prefetch(arr);
    }
    changed |= applyInBrick(getNodeChild(node, idx), created, depth + 1, b, bit0 + idx * cn, stats);
  }
  finishNode(node, changed);
  return changed;
}

}  // namespace mcq::mapping
