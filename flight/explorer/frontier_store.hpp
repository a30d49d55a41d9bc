#pragma once
// The global frontier store: every frontier cell found so far that is still a
// frontier (leftovers of areas the vehicle left are kept), grouped into clusters.
// A cluster is the set of frontier cells in one cube of a coarse grid; its goal is a
// view point, a free cell near the cluster centroid, not a lone voxel.
//
// Layout (chosen by profiling): the cells are kept per 8x8x8-cell block (the
// CellStateReader's blocks) as a bitmap plus each cell's count of unknown
// neighbours, so the 26 neighbours of a changed cell are found in one or a few
// block lookups instead of 26 probes of a large hash table (random cache misses).
// A cell's centre and cluster follow from its key, so nothing else is stored per
// cell; a cluster keeps its size and the sum of its cells' centres.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "explorer/cell_state.hpp"
#include "explorer/view_point.hpp"
#include "map_core/block_index.hpp"
#include "map_core/hash_map.hpp"

namespace mcq::explorer {

using ClusterId = std::uint64_t;

struct FrontierCluster {
  ClusterId id = 0;
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d view_point_W = Eigen::Vector3d::Zero();
  std::size_t num_cells = 0;
  bool inaccessible = false;
};

class FrontierStore {
 public:
  /// cluster_size_m: edge of the clustering grid cube.
  /// unmark_after_changes: changed cells in a cluster's cube that lift its
  /// inaccessible mark.
  /// view_point_clearance_m, view_point_max_shift_m: see ViewPointClearance (0: off).
  FrontierStore(double cluster_size_m, int unmark_after_changes, double view_point_clearance_m = 0.0,
                double view_point_max_shift_m = 0.0);

  /// The keys are cells of an OcTree of this resolution (default 0.2 m). Set it
  /// before adding cells (changing it with cells stored moves them).
  void setResolution(double resolution_m) { resolution_m_ = resolution_m; }
  /// Centre of a cell: OcTree::keyToCoord's formula in double, without its
  /// narrowing to float (which GCC 12's vectoriser drops in some inlined
  /// copies and keeps in others, so the float values were not reproducible).
  Eigen::Vector3d centreOf(const octomap::OcTreeKey& key) const;

  /// Adds a frontier cell with its number of unknown neighbours; a re-detected
  /// cell (a leftover seen again) merges back: only its count is refreshed.
  /// Returns true when it was new.
  bool add(const octomap::OcTreeKey& key, int unknown_neighbours);
  /// The stored unknown-neighbour count of a cell, nullptr if not stored.
  std::int8_t* unknownNeighbours(const octomap::OcTreeKey& key);
  /// Removes a cell that is no longer a frontier; true if it was stored.
  bool remove(const octomap::OcTreeKey& key);
  bool contains(const octomap::OcTreeKey& key) const;
  /// For the 3x3x3 cells around key (index (dx+1)*9 + (dy+1)*3 + (dz+1), as
  /// CellStateReader::neighbourhood): the stored unknown-neighbour count, nullptr
  /// where no frontier is stored; false when none is. Most changed cells have no
  /// stored frontier near them and cost one or a few lookups of a small map. The
  /// pointers stay valid until the next add().
  bool storedNeighbourhood(const octomap::OcTreeKey& key, std::int8_t* out[27]);

  /// Removes the stored cells within radius_m of p_W (Alg. 1's known sphere).
  std::size_t removeWithin(const Eigen::Vector3d& p_W, double radius_m);

  /// A map cell at p_W changed: it counts towards lifting the inaccessible mark of
  /// the clusters in its cube and the 26 cubes around it (the planner may now find
  /// a way there). Counted per cube; takes effect at flushMapChanges().
  void noteMapChange(const Eigen::Vector3d& p_W);
  /// Applies the changes noted since the last flush to the inaccessible marks.
  void flushMapChanges();
  /// Marks a cluster inaccessible; false if no such cluster.
  bool markInaccessible(ClusterId id);
  ClusterId clusterIdOf(const Eigen::Vector3d& p_W) const;

  /// Recomputes centroids and view points of clusters changed since the last call.
  void refresh(CellStateReader& reader);

  std::vector<FrontierCluster> clusters() const;
  const FrontierCluster* cluster(ClusterId id) const;
  std::size_t numCells() const { return num_cells_; }
  std::size_t numClusters() const { return bucket_index_.size(); }

 private:
  struct Bucket {
    FrontierCluster info;
    std::size_t cells = 0;
    // Sum of the members' keys (offset from the map centre): exact, so the
    // centroid does not depend on the order cells came and went.
    std::int64_t sum_key[3] = {0, 0, 0};
    bool dirty = true;
  };
  struct Block {
    std::uint64_t bits[8] = {};         // bit (y << 3 | z) of word x: cell (x, y, z) stored
    std::int8_t unknown[512] = {};      // its count of unknown neighbours (x major, z minor)
    std::uint32_t members = 0;
  };
  ClusterId bucketOf(const Eigen::Vector3d& p_W) const;
  ClusterId bucketOf(long ix, long iy, long iz) const;
  Bucket* bucket(ClusterId id);
  Block* blockOf(const octomap::OcTreeKey& key);
  const Block* blockOf(const octomap::OcTreeKey& key) const;
  /// Calls f(key) for each stored cell with key in [lo, hi] (inclusive, per axis).
  template <class F>
  void forEachIn(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi, F&& f) const;

  /// Centroid and view point of one changed cluster.
  void refreshOne(CellStateReader& reader, Bucket& b);
  /// Moves b's view point away from the walls if that gives it the clearance.
  void clearViewPoint(CellStateReader& reader, Bucket& b);

  double cluster_size_m_;
  int unmark_after_changes_;
  double vp_clearance_m_, vp_shift_m_;
  ViewPointClearance vp_{0.0, 0.0, 0.2};  // rebuilt for the resolution in refresh()
  double vp_resolution_m_ = 0.0;
  double resolution_m_ = 0.2;
  std::size_t num_cells_ = 0;
  map_core::BlockIndex<> block_index_;  // block key -> index into blocks_ (erased blocks' reused)
  std::vector<Block> blocks_;
  map_core::HashMap<std::uint32_t> bucket_index_{1u << 12};  // cluster id -> index into buckets_
  std::vector<Bucket> buckets_;
  std::vector<std::uint32_t> free_buckets_;
  std::vector<std::uint32_t> dirty_;  // refresh()'s changed clusters (reused)
  // Inaccessible marks -> changes still needed to lift them; kept while a cluster
  // is empty too, so a cluster that reappears in the same cube stays marked.
  std::unordered_map<ClusterId, int> inaccessible_;
  // Changed cells per cube since the last flushMapChanges() (only while marks exist).
  map_core::HashMap<int> cube_changes_{1u << 12};
  ClusterId last_cube_ = ~0ull;  // consecutive changes in one cube are counted here first
  int last_cube_pending_ = 0;
};

}  // namespace mcq::explorer
