#pragma once
// An octomap::OcTree that can apply one scan's worth of updates in a single
// depth-first descent. Behaviourally it is a plain OcTree (same type name in .bt
// files, same node type); it only adds applySortedUpdates().
#include <cstdint>
#include <memory>
#include <vector>

#include <octomap/OcTree.h>

#include "map_core/key_set.hpp"
#include "mapping/scan_bricks.hpp"

namespace mcq::mapping {

/// One leaf update is a 64-bit code: the key's Morton code (map_core/keys.hpp)
/// in bits 0..47, and kOccupiedBit set for a hit (clear for a miss).
constexpr std::uint64_t kOccupiedBit = 1ull << 63;
constexpr std::uint64_t kMortonMask = (1ull << 48) - 1;

/// A cell whose state changed: newly known (was unknown) or occupancy flipped.
/// occupied: its state right after the update that logged it; an insertion
/// updates each cell once, so within one insertion's log that is its state now
/// (readers can skip the tree descent: explorer/cell_state.hpp).
struct ChangedCell {
  octomap::OcTreeKey key;
  bool newly_known;
  bool occupied;
};

/// An OcTree whose nodes live in pools owned by the tree (one allocation per block of
/// nodes instead of one `new` per node: OctoMap's allocator was a third of a scan
/// into unmapped space). Only this class may create or delete its nodes, so the
/// OcTree is a private base: outside code gets it read-only through octree().
class MapTree : private octomap::OcTree {
 public:
  /// reserve_nodes: nodes (16 bytes; child arrays of 64 bytes for a quarter as many)
  /// allocated and faulted in now, so that scans into unmapped space do not pay the
  /// page faults (measured ~12 us each on this loaded VM); 0 reserves nothing.
  explicit MapTree(double resolution_m, std::size_t reserve_nodes = 0);
  ~MapTree();
  MapTree(const MapTree&) = delete;
  MapTree& operator=(const MapTree&) = delete;

  /// The tree, read-only (queries, iterators, writeBinaryConst, copies).
  const octomap::OcTree& octree() const { return *this; }
  // Configuration and the read-only queries callers use on the tree itself.
  using octomap::OcTree::changedKeysBegin;
  using octomap::OcTree::changedKeysEnd;
  using octomap::OcTree::coordToKeyChecked;
  using octomap::OcTree::enableChangeDetection;
  using octomap::OcTree::getNumLeafNodes;
  using octomap::OcTree::numChangesDetected;
  using octomap::OcTree::resetChangeDetection;
  using octomap::OcTree::search;
  using octomap::OcTree::setClampingThresMax;
  using octomap::OcTree::setClampingThresMin;
  using octomap::OcTree::setProbHit;
  using octomap::OcTree::setProbMiss;
  using octomap::OcTree::size;
  using octomap::OcTree::writeBinaryConst;
  /// OctoMap's change map (filled only while enableChangeDetection(true)).
  const octomap::KeyBoolMap& octomapChangedKeys() const { return changed_keys; }

  struct BatchStats {
    std::size_t leaves_created = 0;  ///< new max-depth leaves (newly known cells)
    std::size_t leaves_updated = 0;  ///< leaves whose log-odds were touched
  };

  /// Applies each update of a finalized ScanBricks once, in one depth-first descent.
  /// The result equals calling updateNode(key, occupied, false) for each update in
  /// turn (pruning, inner-node occupancy, clamping and change detection included),
  /// but shared upper levels are visited once, and below a brick node the children
  /// holding updates are found from bit ranges.
  BatchStats applyBricks(const ScanBricks& bricks);

  /// Drops from a finalized scan the updates that cannot change a cell: misses on
  /// cells at the lower clamp, hits on cells at the upper clamp (updateNode's early
  /// abort). In a map of earlier scans that is most of a scan; returns how many.
  std::size_t dropClampedUpdates(ScanBricks& scan) const { return scan.removeKnown(clamped_); }

  /// The same for a list of codes (any order, keys unique): they are put in bricks.
  BatchStats applySortedUpdates(const std::vector<std::uint64_t>& codes);

  /// Cells changed by applySortedUpdates since clearChangeLog(), each listed once.
  /// Cheaper than OctoMap's own change map (a node-based hash map), which is kept
  /// in addition only while enableChangeDetection(true).
  const std::vector<ChangedCell>& changeLog() const { return change_log_; }
  void clearChangeLog();

 private:
  struct BrickView;
  // Both return true when the subtree changed (a leaf updated, a node created).
  bool applyTop(octomap::OcTreeNode* node, bool just_created, unsigned depth,
                const ScanBricks::Entry* begin, const ScanBricks::Entry* end,
                const ScanBricks& bricks, BatchStats& stats);
  bool applyInBrick(octomap::OcTreeNode* node, bool just_created, unsigned depth,
                    const BrickView& b, unsigned bit0, BatchStats& stats);
  void finishNode(octomap::OcTreeNode* node, bool changed);
  void prefetchChildren(const octomap::OcTreeNode* node, unsigned mask) const;
  void updateLeaf(octomap::OcTreeNode* leaf, bool just_created, std::uint64_t code,
                  std::uint64_t packed_key, BatchStats& stats);
  // A new node all of whose n cells get the same update: made one pruned leaf.
  void fillFresh(octomap::OcTreeNode* node, const BrickView& b, unsigned bit0, unsigned n,
                 bool occupied, BatchStats& stats);
  // The leaves (mask, occupied ones in occ) under a node created by this scan.
  void newLeaves(octomap::OcTreeNode* node, const BrickView& b, unsigned bit0, unsigned mask,
                 unsigned occ, BatchStats& stats);
  float fresh_hit_ = 0.0f, fresh_miss_ = 0.0f;  // a new leaf's log-odds (applyBricks)
  bool fresh_hit_clamped_ = false, fresh_miss_clamped_ = false;
  // Node storage (map_tree.cpp): every node and child array of this tree.
  struct Pools;
  octomap::OcTreeNode* newNode();
  octomap::OcTreeNode* newChild(octomap::OcTreeNode* node, unsigned idx);
  void expand(octomap::OcTreeNode* node);
  std::unique_ptr<Pools> pools_;

  std::vector<ChangedCell> change_log_;
  map_core::KeySet flipped_;  // cells already in change_log_ because they flipped
  ScanBricks code_bricks_;  // scratch of applySortedUpdates
  // Every cell at the lower clamp (free bitmap) or the upper one (occupied bitmap).
  // Never cleared: only this class updates the tree, updateLeaf keeps it in step.
  ScanBricks clamped_;
  bool wouldChange(const octomap::OcTreeNode* node, bool any_free, bool any_occupied) const;
};

}  // namespace mcq::mapping
