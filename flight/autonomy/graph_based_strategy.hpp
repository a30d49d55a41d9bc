#pragma once
// Baseline: the graph-based planner after GBPlanner (flight/gbplanner,
// docs/baselines.md) as a goal strategy. Each local iteration gives the end
// of the best path (cut to 5 m) as the goal, flown by the pipeline's D*+
// like every other goal; the next iteration starts when the vehicle is
// within path_end_dist_m of it (published path_end_dist_thr). When the local
// gain is exhausted the global graph gives a re-position goal, kept until
// reached; no frontier left in the global graph ends exploration. The map
// view: states from the OctoMap, "the vehicle fits" from the D*+ cost layer
// (the planner's 1.3 m clearance) and a known-free cell.
#include <memory>

#include "autonomy/goal_strategy.hpp"
#include "gbplanner/graph_planner.hpp"

namespace mcq::autonomy {

struct GraphBasedConfig {
  gbplanner::GraphPlannerConfig planner;
  double path_end_dist_m = 1.75;  // published path_end_dist_thr (planner_control_interface)
};

class GraphBasedStrategy final : public GoalStrategy {
 public:
  explicit GraphBasedStrategy(const GraphBasedConfig& config);
  const char* name() const override { return mission::kStrategyGraph; }
  void explore(GoalServices& s, const ExplorationInput& in, explorer::ExplorationResult& r,
               ExplorationOutput& out) override;
  std::optional<std::vector<Eigen::Vector3d>> homePath(GoalServices& s, const Eigen::Vector3d& p_W,
                                                       const Eigen::Vector3d& home_W) override;
  const gbplanner::GraphPlanner& planner() const { return planner_; }
  std::uint64_t localIterations() const { return local_iterations_; }
  std::uint64_t globalIterations() const { return global_iterations_; }

 private:
  GraphBasedConfig config_;
  gbplanner::GraphPlanner planner_;
  GoalKind mode_ = GoalKind::None;  // of the goal flown: Direct (local) or Reposition (global)
  Eigen::Vector3d exploring_dir_W_ = Eigen::Vector3d::Zero();
  std::uint64_t local_iterations_ = 0, global_iterations_ = 0;
};

}  // namespace mcq::autonomy
