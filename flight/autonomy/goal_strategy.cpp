#include "autonomy/goal_strategy.hpp"

#include <limits>

#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/graph_based_strategy.hpp"
#include "autonomy/incremental_frontier_strategy.hpp"
#include "autonomy/nearest_frontier_strategy.hpp"

namespace mcq::autonomy {

std::unique_ptr<GoalStrategy> makeGoalStrategy(const std::string& name, const ExplorationPipelineConfig& config) {
  if (name == mission::kStrategyIncremental) return std::make_unique<IncrementalFrontierStrategy>();
  if (name == mission::kStrategyNearest) return std::make_unique<NearestFrontierStrategy>(config.nearest);
  if (name == mission::kStrategyGraph) {
    GraphBasedConfig g = config.graph;
    g.planner.gain.range_m = config.mapper.max_range_m;  // what a view there can add to the map
    return std::make_unique<GraphBasedStrategy>(g);
  }
  return nullptr;
}

double GoalServices::knownTop_m() const {
  if (mapper().tree().size() == 0) return -std::numeric_limits<double>::infinity();
  double x = 0.0, y = 0.0, z = 0.0;
  mapper().tree().getMetricMax(x, y, z);
  return z;
}

bool setAsideIfStalled(GoalState& g, explorer::Explorer& ex, const ExplorationInput& in, ExplorationOutput& out) {
  if (!g.has_goal || !g.progress.stalled(in.t_s, (in.p_W - g.goal_W).norm())) return false;
  out.goal_stalled = true;
  out.stalled_goal_W = g.goal_W;
  ++g.stalled_goals;
  ex.markInaccessible(g.goal_W);
  g.has_goal = false;
  g.progress.stop();
  return true;
}

}  // namespace mcq::autonomy
