#include "autonomy/goal_strategy.hpp"

#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/incremental_frontier_strategy.hpp"
#include "autonomy/nearest_frontier_strategy.hpp"

namespace mcq::autonomy {

std::unique_ptr<GoalStrategy> makeGoalStrategy(const std::string& name, const ExplorationPipelineConfig& config) {
  if (name == mission::kStrategyIncremental) return std::make_unique<IncrementalFrontierStrategy>();
  if (name == mission::kStrategyNearest) return std::make_unique<NearestFrontierStrategy>(config.nearest);
  return nullptr;
}

}  // namespace mcq::autonomy
