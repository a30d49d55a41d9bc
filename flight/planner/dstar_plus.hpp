#pragma once
// D*+ (Karlsson et al. 2021): D* Lite (Koenig & Likhachev 2002, optimised
// version: km, g/rhs, priority queue with lazy deletion) on the D*+ cost
// model with unknown-space and risk costs (see cost_map.hpp).
//
// The search runs backward from the goal, so moving the start and map
// changes near the vehicle are repaired incrementally by replan().
//
// Contract: the cost layer is built from the map on the first plan() and
// whenever plan()/updateCells() is given a different map object; after that
// the caller reports every map change through updateCells() (the explorer
// already knows the keys each scan changed). resetMap() forces a rebuild.
// Safety net: if the map's node count differs from the one seen at the last
// build/updateCells() (changes were not reported, e.g. updateCells() skipped
// while no goal was set), plan() and replan() rebuild the layer and search
// afresh. It cannot see value-only changes: keep reporting every scan.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "planner/cost_map.hpp"
#include "planner/path.hpp"
#include "planner/quad_heap.hpp"

namespace octomap {
class OcTree;
}

namespace mcq::planner {

class DStarPlus {
 public:
  struct Config {
    CostConfig cost;
    std::size_t max_expansions = 2'000'000;  // per call; reported as kExpansionCap
    double snap_radius_m = 1.0;              // start/goal snapping to a free cell
    bool simplify = true;                    // line-of-sight shortcut of the output
    // A map change that raises the cost-to-goal of a vertex with
    // g < near_goal_fraction * g(start) makes the next replan() a fresh
    // search: a change near the goal invalidates most of the backward search
    // tree, and repairing it costs several fresh searches (bench_dstar case 2).
    // 0 disables (always repair).
    double near_goal_fraction = 0.5;
    // Memory bound of the search: a repair that leaves more nodes than this
    // makes the next replan() a fresh search, which also gives back the node
    // table's memory (a planner repaired for a whole mission, like the one
    // rooted at home, would otherwise keep every node it ever touched).
    std::size_t max_nodes = 1'000'000;
    // Repair termination from the vehicle's side: when the backward search
    // is not yet done for the current start, a forward A* from the start
    // that stops at vertices the backward search has already proven exact
    // (forwardRepair, in dstar_plus.cpp) may expand at most this many cells;
    // past it the usual D* Lite loop finishes the repair. A change next to
    // the vehicle raises g(start), and the backward loop must then settle
    // every cell keyed under the new g(start), i.e. the whole tube to the
    // goal (bench_dstar case 1: 8752 expansions); the forward search needs
    // only the cells around the detour. 0 disables it (plain D* Lite).
    std::size_t forward_budget = 4096;
    // The loop's own expansions in a repair before the forward search is
    // tried: a repair that needs fewer is the plain D* Lite repair (same
    // path), and a forward answer, which leaves the backward repair
    // unfinished, advances it by this much at each later call.
    std::size_t forward_after = 512;
  };

  // With its own cost layer (built from config.cost).
  explicit DStarPlus(const Config& config);
  // On a cost layer shared with other planners (one map, one risk layer,
  // one cache; config.cost is then not used). Whoever updates the layer
  // passes the changed cells to every planner on it (costsChanged); a
  // planner that missed an update, a rebuild or a bound growth of its layer
  // notices it by the layer's counters and searches afresh.
  DStarPlus(const Config& config, std::shared_ptr<CostMap> layer);
  // A copy of this planner's search on a deep copy of its layer (tests and
  // benchmarks replay a change on the same starting state).
  DStarPlus forkWithLayerCopy() const;

  // New goal: a new search (the cost layer is reused if `map` is the map it
  // was built from). False with lastStats().reason on failure.
  bool plan(const octomap::OcTree& map, const Eigen::Vector3d& start_W,
            const Eigen::Vector3d& goal_W, Path& out);

  // The map changed at these full-resolution keys: update the affected cells'
  // costs (risk layer included) and the D* Lite vertices on their edges.
  // (Updates the layer, then costsChanged().) On a shared layer, update the
  // layer once with CostMap::update() and call costsChanged() on each planner.
  void updateCells(const octomap::OcTree& map, const std::vector<octomap::OcTreeKey>& changed);
  // The layer was updated once, and these are the cells whose cost changed
  // (CostMap::update's output): repair the D* Lite vertices on their edges.
  void costsChanged(const std::vector<CellIndex>& cells);

  // The vehicle moved and/or cells changed: incremental repair (km update).
  bool replan(const Eigen::Vector3d& start_W, Path& out);

  void resetMap() { map_dirty_ = true; }
  bool hasGoal() const { return has_goal_; }
  const PlanStats& lastStats() const { return stats_; }
  CostMap& costMap() { return *costs_; }
  const std::shared_ptr<CostMap>& costLayer() const { return costs_; }
  std::size_t nodeCount() const { return nodes_.size(); }
  // Heap bytes of the search (nodes, queue, scratch), without the layer.
  std::size_t searchBytes() const {
    return nodes_.memoryBytes() + fwd_.memoryBytes() + fwd_open_.capacity() * sizeof(FwdEntry) + open_.capacity() * sizeof(Entry) + touched_.memoryBytes() +
           changed_cells_.capacity() * sizeof(CellIndex) + outside_.memoryBytes() +
           settled_blocks_.memoryBytes();
  }

 private:
  struct Key {
    double k1 = CostMap::kInf, k2 = CostMap::kInf;
    bool operator<(const Key& o) const { return k1 < o.k1 || (k1 == o.k1 && k2 < o.k2); }
    bool operator==(const Key& o) const { return k1 == o.k1 && k2 == o.k2; }
  };
  struct Node {
    double g = CostMap::kInf;
    double rhs = CostMap::kInf;
    Key key;          // key of the live queue entry when open
    float cost = 0;   // cell cost copy (refreshed by updateCells): saves a lookup per edge
    bool open = false;
  };
  struct Entry {
    Key key;
    std::uint64_t cell;
  };
  struct EntryLess {
    bool operator()(const Entry& a, const Entry& b) const { return a.key < b.key; }
  };

  // Node table slots held from the start (6 MB): a repair that floods a few
  // thousand cells then never rehashes (growing the table was a third of a
  // worst-case repair's time, bench_dstar case 1).
  static constexpr std::size_t kInitialNodes = std::size_t{1} << 14;
  void ensureCostLayer(const octomap::OcTree& map);
  void syncLayer();
  Node* nodeAt(const CellIndex& c);  // inserts with the current cell cost
  void startSearch();
  double h(const CellIndex& a, const CellIndex& b) const;
  Key calculateKey(const CellIndex& s, const Node& n) const;
  void updateVertex(const CellIndex& s);
  void updateVertex(const CellIndex& s, std::uint64_t key, Node* n);
  double minSuccessor(const CellIndex& s);
  bool topKey(Key& k);
  // D* Lite's ComputeShortestPath. False: max_expansions reached. It also
  // stops (at_limit_) once the smallest queued k1 reaches k1_limit and the
  // call has expanded at least min_expansions.
  bool computeShortestPath(double k1_limit = CostMap::kInf, std::size_t min_expansions = 0);
  // 1: answered into `out` (optimal), 0: gave up (budget, or no meeting
  // found), the caller runs computeShortestPath().
  int forwardRepair(const Eigen::Vector3d& start_W, Path& out);
  // Path from the cells of `prefix` (start first; empty: from start_) down
  // the g values to the goal, with cost `cost` (kInf: g of the first cell).
  bool extractPath(const Eigen::Vector3d& start_W, Path& out,
                   std::vector<CellIndex> prefix = {}, double cost = CostMap::kInf);
  bool fail(PlanResult r, const std::string& reason);

  Config config_;
  std::shared_ptr<CostMap> costs_;
  bool map_dirty_ = false;  // resetMap(): rebuild the layer on the next call
  // The layer's counters when this planner last matched its search to it.
  std::uint64_t seen_builds_ = 0, seen_bound_ = 0, seen_version_ = 0;
  bool restart_ = false;  // bound grew or map replaced: next replan searches afresh
  bool has_goal_ = false;
  CellIndex start_, last_, goal_;
  Eigen::Vector3d goal_W_ = Eigen::Vector3d::Zero();
  bool goal_snapped_ = false;
  double km_ = 0.0;
  map_core::HashMap<Node> nodes_;
  QuadHeap<Entry, EntryLess> open_;
  std::vector<CellIndex> changed_cells_;  // scratch, kept to avoid reallocation
  map_core::HashMap<std::uint8_t> touched_;  // de-duplicates vertex updates within one update
  // Cells outside the layer's search bound next to a settled vertex: the
  // only cells whose edges to the search tree a bound growth can open
  // (their cost goes from inf to finite). A growth re-evaluates those now
  // inside instead of restarting the search.
  map_core::HashMap<std::uint8_t> outside_;
  std::vector<CellIndex> grown_;  // scratch of costsChanged()
  // 8^3-cell blocks holding a cell this search has settled (the only cells
  // whose g can be finite). A changed cell none of whose 26 neighbours lies
  // in such a block touches no finite g, so costsChanged() skips it: most
  // cells a scan changes are far from a search (in a flight step they were
  // three quarters of the cost layer's time, bench_cost_layer).
  map_core::HashMap<std::uint8_t> settled_blocks_;
  std::uint64_t last_settled_block_ = map_core::kNoKey;
  bool nearSettled(const CellIndex& c) const;
  PlanStats stats_;
  // Cost of the last path returned (the near-goal rule's reference: g(start)
  // is not brought up to date when forwardRepair() answers).
  double last_cost_ = CostMap::kInf;
  bool capped_ = false;  // the last backward loop stopped at max_expansions
  bool at_limit_ = false;  // the last computeShortestPath() stopped at its k1_limit
  // Smallest queued k1 when the backward loop last finished: the level the
  // search was complete to (a repair first runs the loop up to it).
  double frontier_k1_ = CostMap::kInf;
  // forwardRepair() scratch, one entry per cell it has looked at: cost from
  // the start, parent, the cell's cost, and g if the backward search has
  // proven it exact (a meeting vertex: never expanded), so that each cell's
  // node and cost are looked up once per forward search.
  struct Fwd {
    double f = CostMap::kInf;
    double g_final = CostMap::kInf;
    std::uint64_t parent = map_core::kNoKey;
    float cost = 0.0f;
    bool closed = false;
  };
  struct FwdEntry {
    double key;
    double f;
    std::uint64_t cell;
  };
  struct FwdLess {
    bool operator()(const FwdEntry& a, const FwdEntry& b) const {
      return a.key < b.key || (a.key == b.key && a.f > b.f);
    }
  };
  map_core::HashMap<Fwd> fwd_;
  QuadHeap<FwdEntry, FwdLess> fwd_open_;
  Node* top_node_ = nullptr;    // node of the live top entry (topKey)
  std::int64_t key_delta_[26];  // packCell(c + d_i) - packCell(c)
  double edge_half_[26];        // 0.5 * resolution * |d_i|: edge cost = this * (C_a + C_b)
};

}  // namespace mcq::planner
