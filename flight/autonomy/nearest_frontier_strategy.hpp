#pragma once
// Baseline: classic frontier exploration (Yamauchi 1997, "A frontier-based
// approach for autonomous exploration"): the goal is the reachable frontier
// of least path cost from the vehicle; the vehicle flies to it (heading along
// the path, as for every strategy) and chooses again when it is reached, gone
// (seen), refused by the planner or stalled. It plans while flying, as the
// paper's method does; only the selection rule differs (docs/baselines.md).
//
// Frontiers are the explorer's clusters and their view points (the same
// Alg. 1 cells as the paper's method; Alg. 2's D/I split is not used to
// choose, only to label the goal for the record: a goal outside D is flown
// as a re-position). Path cost: Yamauchi's, a shortest-path search from the
// vehicle over the grid, here one Dijkstra search on the D*+ cost layer
// (the cell and edge costs D*+ minimises: length, unknown space, risk) that
// prices every frontier at once. The cheapest is then planned by D*+; one
// D*+ refuses is set aside and the next tried (max_searches_per_scan).
// Ranking by straight-line distance and confirming a few by D*+ was tried
// first: with a budget of 4 searches, 4 view points of one open tube end
// 5.6 m away in a straight line (38 m by path) used it up before the 9 m
// frontier was searched (test_autonomy_strategies).
#include "autonomy/goal_strategy.hpp"

namespace mcq::autonomy {

struct NearestFrontierConfig {
  int max_searches_per_scan = 4;  // D*+ searches per scan at most (bounded work, as the paper's 4 tries)
  std::size_t max_expansions = 400000;  // cells the pricing search settles at most
  // Yamauchi's minimum frontier size, "roughly the size of the robot": a
  // cluster with fewer frontier cells is not a goal (docs/baselines.md, tuning).
  std::size_t min_cluster_cells = 30;
};

// Least path cost over the cost layer from p_W (snapped like a D*+ start) to
// each target cell, D*+ cost units; infinity where not reached (unreachable,
// or not settled within max_expansions: capped is then true).
std::vector<double> pathCostsFrom(planner::CostMap& layer, const Eigen::Vector3d& p_W, double snap_radius_m,
                                  const std::vector<planner::CellIndex>& targets, std::size_t max_expansions,
                                  bool& capped);

class NearestFrontierStrategy final : public GoalStrategy {
 public:
  explicit NearestFrontierStrategy(const NearestFrontierConfig& config = {}) : config_(config) {}
  const char* name() const override { return mission::kStrategyNearest; }
  void explore(GoalServices& s, const ExplorationInput& in, explorer::ExplorationResult& r,
               ExplorationOutput& out) override;

 private:
  NearestFrontierConfig config_;
  GoalKind goal_kind_ = GoalKind::None;  // of the goal flown
  Eigen::Vector3d path_end_W_ = Eigen::Vector3d::Constant(1e9);  // end of the last path planned to it
};

}  // namespace mcq::autonomy
