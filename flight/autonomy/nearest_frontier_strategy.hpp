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
// as a re-position). Path cost: the length of the D*+ path. The candidates
// are ranked by straight-line distance, a lower bound of any path's length,
// and D*+ confirms them in that order until the next bound is no shorter
// than the best path found (then the best is exact among all frontiers), or
// max_searches_per_scan searches were made (then it is the best of those).
#include "autonomy/goal_strategy.hpp"

namespace mcq::autonomy {

struct NearestFrontierConfig {
  int max_searches_per_scan = 4;  // D*+ searches per scan at most (bounded work, as the paper's 4 tries)
};

class NearestFrontierStrategy final : public GoalStrategy {
 public:
  explicit NearestFrontierStrategy(const NearestFrontierConfig& config = {}) : config_(config) {}
  const char* name() const override { return mission::kStrategyNearest; }
  void explore(GoalServices& s, const ExplorationInput& in, explorer::ExplorationResult& r,
               ExplorationOutput& out) override;

 private:
  NearestFrontierConfig config_;
  GoalKind goal_kind_ = GoalKind::None;  // of the goal flown
};

}  // namespace mcq::autonomy
