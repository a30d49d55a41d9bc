#pragma once
// The global frontier store: every frontier cell found so far that is still a
// frontier (leftovers of areas the vehicle left are kept), grouped into clusters.
// A cluster is the set of frontier cells in one cube of a coarse grid; its goal is a
// view point, a free cell near the cluster centroid, not a lone voxel.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "explorer/cell_state.hpp"
#include "explorer/flat_key_map.hpp"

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
  FrontierStore(double cluster_size_m, int unmark_after_changes);

  /// Adds a frontier cell with its number of unknown neighbours; a re-detected
  /// cell (a leftover seen again) merges back: only its count is refreshed.
  /// Returns true when it was new.
  bool add(const octomap::OcTreeKey& key, const Eigen::Vector3d& p_W, int unknown_neighbours);
  /// The stored unknown-neighbour count of a cell, nullptr if not stored.
  int* unknownNeighbours(const octomap::OcTreeKey& key);
  /// Removes a cell that is no longer a frontier; true if it was stored.
  bool remove(const octomap::OcTreeKey& key);
  bool contains(const octomap::OcTreeKey& key) const;
  /// Which of the 3x3x3 cells around key are stored (index (dx+1)*9 + (dy+1)*3 +
  /// (dz+1), as CellStateReader::neighbourhood); false when none is. Reads a
  /// bitmap of the stored cells per 8x8x8 block: most changed cells have no stored
  /// frontier near them, and one lookup in that small map then replaces 26 in the
  /// store (random probes of a large table were the cost, issue 4).
  bool storedNeighbourhood(const octomap::OcTreeKey& key, bool out[27]) const;

  /// Removes the stored cells within radius_m of p_W (Alg. 1's known sphere).
  std::size_t removeWithin(const Eigen::Vector3d& p_W, double radius_m);

  /// A map cell at p_W changed: it counts towards lifting the inaccessible mark of
  /// the clusters in its cube and the 26 cubes around it (the planner may now find
  /// a way there).
  void noteMapChange(const Eigen::Vector3d& p_W);
  /// Marks a cluster inaccessible; false if no such cluster.
  bool markInaccessible(ClusterId id);
  ClusterId clusterIdOf(const Eigen::Vector3d& p_W) const;

  /// Recomputes centroids and view points of clusters changed since the last call.
  void refresh(CellStateReader& reader);

  std::vector<FrontierCluster> clusters() const;
  const FrontierCluster* cluster(ClusterId id) const;
  std::size_t numCells() const { return cells_.size(); }
  std::size_t numClusters() const { return buckets_.size(); }

 private:
  struct Bucket {
    FrontierCluster info;
    std::unordered_set<std::uint64_t> cells;  // packed keys
    // Sum of the members' keys (offset from the map centre): exact, so the
    // centroid does not depend on the order cells came and went.
    std::int64_t sum_key[3] = {0, 0, 0};
    bool dirty = true;
  };
  ClusterId bucketOf(const Eigen::Vector3d& p_W) const;
  ClusterId bucketOf(long ix, long iy, long iz) const;
  struct CellEntry {
    ClusterId cluster = 0;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
    int unknown = 0;
  };
  struct BlockBits {
    std::uint64_t w[8] = {};  // bit (y << 3 | z) of word x: cell (x, y, z) of the block
  };
  bool stored(const octomap::OcTreeKey& key) const;
  double cluster_size_m_;
  int unmark_after_changes_;
  FlatKeyMap<CellEntry> cells_;  // packed key -> entry
  FlatKeyMap<BlockBits> bits_;   // block (key >> 3) -> which of its cells are in cells_
  std::unordered_map<ClusterId, Bucket> buckets_;
  // Inaccessible marks -> changes still needed to lift them; kept while a cluster
  // is empty too, so a cluster that reappears in the same cube stays marked.
  std::unordered_map<ClusterId, int> inaccessible_;
};

}  // namespace mcq::explorer
