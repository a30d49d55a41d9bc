#pragma once
// D*+ cost layer over an OctoMap (paper Sec. 6.2 "Incrementally Built Map Based
// Planning", Karlsson et al. 2021): per-cell traversal cost
//   C = 1 (free) | C_o (occupied) | C_u (unknown), plus C_u/(d+1) once per
//   cell when d < r, d = Euclidean distance in cells to the closest occupied cell,
// and cells whose clearance is below the vehicle radius are not traversable.
//
// The planning grid is the octree read at a coarser depth (default 0.4 m on a
// 0.2 m map: 8x fewer cells; a coarse node is occupied when any child is, since
// OctoMap stores the max child log-odds in inner nodes). Storage is sparse
// (hash maps over cells), never a dense grid over the cave.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "planner/cell.hpp"
#include "map_core/block_index.hpp"
#include "map_core/hash_map.hpp"
#include "map_core/keys.hpp"

namespace octomap {
class OcTree;
class OcTreeNode;
}

namespace mcq::planner {

// Bad configuration or map (names the offending field).
class PlannerConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CostConfig {
  double resolution_m = 0.4;        // planning cell edge; map resolution * 2^k, k >= 0
  double cost_unknown = 5.0;        // C_u
  double cost_occupied = 100.0;     // C_o (>> C_u); only reachable when vehicle_radius_m == 0
  int risk_radius_vox = 5;          // r, in planning cells
  double vehicle_radius_m = 1.0;    // clearance needed from the wall surface (incl. margin)
  double bound_margin_m = 3.0;      // search bound = known-map bbox grown by this
  // Cost cache: this many 8^3-cell blocks (power of two), direct-mapped, so
  // its memory is fixed (2048 blocks = 5.3 MB) however long the mission.
  int cost_cache_blocks = 2048;
  void validate() const;            // throws PlannerConfigError naming the field
};

enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

class CostMap {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  explicit CostMap(const CostConfig& config);

  // From scratch: reads every occupied node at the planning depth, builds the
  // distance (risk/clearance) layer and the search bound. Throws
  // PlannerConfigError if the map resolution does not divide resolution_m.
  void build(const octomap::OcTree& map);

  // The map changed at these (full-resolution) keys: refresh occupancy and the
  // distance layer around them. Appends every cell whose cost may have changed
  // to `cost_changed` (no duplicates within one call). Returns true if the
  // search bound grew (cells outside the old bound became traversable).
  bool update(const std::vector<octomap::OcTreeKey>& changed,
              std::vector<CellIndex>& cost_changed);

  bool built() const { return map_ != nullptr; }
  // True if `map` is not the map of the layer or its node count differs from
  // the one seen at the last build()/update() (changes were not reported).
  bool stale(const octomap::OcTree& map) const;
  // Counters that let several planners share one layer: build() bumps
  // builds(), every build()/update() bumps version(), a bound growth bumps
  // boundVersion(). A planner that missed one of them searches afresh.
  std::uint64_t builds() const { return builds_; }
  std::uint64_t version() const { return version_; }
  std::uint64_t boundVersion() const { return bound_version_; }
  const octomap::OcTree* map() const { return map_; }
  const CostConfig& config() const { return config_; }

  // Traversal cost of a cell; kInf if outside the bound or without clearance.
  // Inline fast path (the searches call it for every new neighbour): a
  // resident cache block with the cell's cost filled in.
  double cost(const CellIndex& c) {
    if (map_ == nullptr || !inBound(c)) return kInf;  // not cached: the bound may grow
    const std::uint64_t bk = map_core::blockKey(c);
    const CacheBlock& b = cache_[slotOf(bk)];
    if (b.key == bk) {
      const float v = b.cost[map_core::indexInBlock(c)];
      if (v >= 0.0f) return v;  // kUncached is negative
    }
    return costSlow(c);
  }
  bool traversable(const CellIndex& c) { return cost(c) < kInf; }
  CellState state(const CellIndex& c) const;  // read from the octree
  CellState cachedState(const CellIndex& c);  // the same through the cost cache
  bool inBound(const CellIndex& c) const {
    return c.x >= bound_min_.x && c.y >= bound_min_.y && c.z >= bound_min_.z &&
           c.x <= bound_max_.x && c.y <= bound_max_.y && c.z <= bound_max_.z;
  }
  // Squared distance (cells^2) to the closest occupied cell, or -1 if beyond
  // the layer radius.
  int distanceSq(const CellIndex& c) const;

  // Edge cost between 26-neighbours: length * mean cell cost.
  double edgeCost(const CellIndex& a, double cost_a, const CellIndex& b, double cost_b) const {
    if (cost_a == kInf || cost_b == kInf) return kInf;
    const int dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return half_len_[dx * dx + dy * dy + dz * dz] * (cost_a + cost_b);
  }

  // True if p_W is finite and inside the octree's addressable extent (bad
  // external input must not reach the integer cell conversion).
  bool validPoint(const Eigen::Vector3d& p_W) const;
  CellIndex cellOf(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d centreOf(const CellIndex& c) const;
  double resolution() const { return config_.resolution_m; }

  // Nearest known-free traversable cell within radius_m of c (c itself if it
  // qualifies). False if none.
  bool snap(const CellIndex& c, double radius_m, CellIndex& out);

  std::size_t occupiedCount() const { return occupied_count_; }
  // Cells held by the distance layer (8^3-cell blocks allocated around walls).
  std::size_t layerCells() const { return blocks_.size() * kBlockCells; }
  // Heap bytes held: occupied set and distance layer (they grow with the
  // walls of the map, like the octree), the fixed cost cache, the scratch.
  std::size_t memoryBytes() const;
  std::size_t cacheBytes() const { return cache_.capacity() * sizeof(CacheBlock); }
  std::size_t cacheFills() const { return cache_fills_; }

 private:
  struct Offset {
    CellIndex d;
    int dist_sq;
  };
  static constexpr std::uint16_t kNoDist = 0xFFFF;  // beyond the layer radius
  static constexpr std::size_t kBlockCells = map_core::kBlockCells;  // the map core's 8^3 blocks
  using Block = std::array<std::uint16_t, kBlockCells>;
  // Cost cache block: the costs of one 8^3 block of cells (kUncachedCost: to
  // be computed); key kNoBlock: slot empty.
  static constexpr std::uint64_t kNoBlock = map_core::kNoKey;
  struct CacheBlock {
    std::uint64_t key = kNoBlock;
    std::array<float, kBlockCells> cost;
    std::array<CellState, kBlockCells> state;  // valid where cost is
  };

  bool isOccupiedCell(const CellIndex& c) const;
  // state(c) through the octree node of c's 8^3 block, remembered from the
  // previous call: the mapper reports its changes brick by brick, so most
  // changed cells of a scan share a block with the one before (one full
  // octree search per block instead of one per cell). Valid while the tree
  // does not change (one update()).
  struct BlockNodeMemo {
    std::uint64_t block = ~std::uint64_t{0};
    const octomap::OcTreeNode* node = nullptr;
  };
  CellState stateVia(const CellIndex& c, BlockNodeMemo& memo) const;
  void addOccupied(const CellIndex& c, std::vector<CellIndex>* touched);
  std::uint16_t* distSlot(const CellIndex& c, bool create);
  void recomputeAround(const CellIndex& c, std::vector<CellIndex>& touched);
  void growBoundTo(const CellIndex& c);
  double costFromState(CellState s, int d2) const;  // without the bound
  CacheBlock& cacheBlock(const CellIndex& c);
  double costSlow(const CellIndex& c);  // fills the block or the cell
  std::size_t slotOf(std::uint64_t block_key) const {
    return static_cast<std::size_t>((block_key * 0x9E3779B97F4A7C15ull) >> 40) & (cache_.size() - 1);
  }
  void fillBlock(CacheBlock& b, std::uint64_t key, const CellIndex& origin);
  void fillStates(const octomap::OcTreeNode* node, unsigned level, int ox, int oy, int oz,
                  std::array<CellState, kBlockCells>& out) const;

  CostConfig config_;
  const octomap::OcTree* map_ = nullptr;
  unsigned shift_ = 0;   // planning depth = tree depth - shift_
  std::vector<Offset> offsets_;      // within the layer radius, sorted by distance
  std::vector<Offset> offsets_xyz_;  // the same sorted by x, y, z (block locality)
  // first_at_d2_[d2]: index in offsets_ of the first offset with dist_sq >= d2.
  std::vector<std::size_t> first_at_d2_;
  double half_len_[4] = {0, 0, 0, 0};  // 0.5 * resolution * {0, 1, sqrt2, sqrt3}
  std::vector<double> risk_by_d2_;  // C_u / (d + 1) for d^2 < r^2, else 0 (d^2 < layer radius^2)
  int layer_radius_sq_ = 0;      // strict upper bound of stored dist_sq
  int blocked_dist_sq_ = 0;      // dist_sq < this -> not traversable
  CellIndex bound_min_, bound_max_;
  map_core::HashMap<std::uint8_t> occupied_;    // 1 occupied, 0 formerly occupied
  // Distance layer (squared cells to the nearest occupied cell): sparse
  // 8^3 blocks so that dilation writes arrays instead of hashing every cell.
  map_core::BlockIndex<> block_of_{1024};  // block key -> blocks_ index (blocks are never erased)
  std::vector<Block> blocks_;
  std::vector<CacheBlock> cache_;     // direct-mapped, fixed size; invalidated per cell
  std::size_t cache_fills_ = 0;
  map_core::HashMap<std::uint8_t> stamp_;      // de-duplicates cost_changed in one update()
  map_core::HashMap<std::uint8_t> processed_;  // de-duplicates changed cells in one update()
  std::size_t occupied_count_ = 0;
  std::size_t seen_map_size_ = 0;
  std::uint64_t builds_ = 0, version_ = 0, bound_version_ = 0;
};

}  // namespace mcq::planner
