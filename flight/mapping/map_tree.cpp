#include "mapping/map_tree.hpp"

#include <cassert>

#include "mapping/key_utils.hpp"

namespace mcq::mapping {

MapTree::BatchStats MapTree::applySortedUpdates(const std::vector<std::uint64_t>& updates) {
  BatchStats stats;
  if (updates.empty()) return stats;
  bool created_root = false;
  if (root == nullptr) {
    root = new octomap::OcTreeNode();
    ++tree_size;
    created_root = true;
  }
  applyRecurs(root, created_root, 0, updates.data(), updates.data() + updates.size(), stats);
  size_changed = true;
  return stats;
}

void MapTree::clearChangeLog() {
  change_log_.clear();
  flipped_.clear();
}

bool MapTree::wouldChange(const octomap::OcTreeNode* node, const std::uint64_t* begin,
                          const std::uint64_t* end) const {
  // Mirrors the early abort of OccupancyOcTreeBase::updateNode: a node clamped at
  // the bound an update pushes towards is not touched (and a pruned one not expanded).
  const float l = node->getLogOdds();
  for (const std::uint64_t* u = begin; u != end; ++u) {
    if ((*u & kOccupiedBit) ? (l < clamping_thres_max) : (l > clamping_thres_min)) return true;
  }
  return false;
}

void MapTree::updateLeaf(octomap::OcTreeNode* leaf, bool just_created, std::uint64_t code,
                         BatchStats& stats) {
  const float delta = (code & kOccupiedBit) ? prob_hit_log : prob_miss_log;
  const bool occ_before = isNodeOccupied(leaf);
  updateNodeLogOdds(leaf, delta);
  ++stats.leaves_updated;
  if (just_created) ++stats.leaves_created;
  const bool flipped = !just_created && occ_before != isNodeOccupied(leaf);
  if (!just_created && !flipped) return;
  const octomap::OcTreeKey key = keyFromMorton(code & kMortonMask);
  if (just_created || flipped_.insert(packKey(key)))
    change_log_.push_back(ChangedCell{key, just_created});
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

void MapTree::applyRecurs(octomap::OcTreeNode* node, bool just_created, unsigned depth,
                          const std::uint64_t* begin, const std::uint64_t* end,
                          BatchStats& stats) {
  if (depth == tree_depth) {
    assert(end - begin == 1);  // keys are unique
    if (!just_created && !wouldChange(node, begin, end)) return;
    updateLeaf(node, just_created, *begin, stats);
    return;
  }
  if (!just_created && !nodeHasChildren(node)) {
    // An existing childless inner node is a pruned block of identical leaves.
    if (!wouldChange(node, begin, end)) return;
    expandNode(node);
  }
  const unsigned shift = 3u * (tree_depth - 1u - depth);
  const std::uint64_t* it = begin;
  while (it != end) {
    const unsigned idx = static_cast<unsigned>((*it >> shift) & 7u);
    const std::uint64_t* group_end = it + 1;
    while (group_end != end && ((*group_end >> shift) & 7u) == idx) ++group_end;
    bool created = false;
    if (!nodeChildExists(node, idx)) {
      createNodeChild(node, idx);
      created = true;
    }
    applyRecurs(getNodeChild(node, idx), created, depth + 1, it, group_end, stats);
    it = group_end;
  }
  if (!pruneNode(node)) node->updateOccupancyChildren();
}

}  // namespace mcq::mapping
