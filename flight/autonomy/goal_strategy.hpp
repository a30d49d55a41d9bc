#pragma once
// Where to go next: the one part of the exploration step that differs between
// the paper's incremental frontier exploration and the baselines it is
// compared with (docs/baselines.md). The map, the frontier store, the D*+
// cost layer and planners, the path home and its energy pricing belong to the
// ExplorationPipeline and are the same for every strategy; a strategy only
// chooses the goal of each scan and asks the pipeline's D*+ for the path.
//
//   incremental_frontier  Alg. 2: least alpha in D, else Eq. 3 in I (the paper)
//   nearest_frontier      Yamauchi 1997: the reachable frontier of least path cost
//   graph_based           after GBPlanner (Dang et al. 2020): local random
//                         geometric graph, volumetric gain, global graph
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "autonomy/goal_progress.hpp"
#include "explorer/explorer.hpp"
#include "mapping/mapper.hpp"
#include "mission/plan.hpp"
#include "planner/cost_map.hpp"
#include "planner/path.hpp"

namespace mcq::autonomy {

enum class GoalKind { None, Direct, Reposition, Home };
const char* toString(GoalKind kind);

struct ExplorationInput;
struct ExplorationOutput;
struct ExplorationPipelineConfig;

// The goal being flown, kept by the pipeline across scans.
struct GoalState {
  bool has_goal = false;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  GoalKind kind = GoalKind::None;      // of the previous output
  double last_direct_t_s = -1e300;     // stamp of the last scan whose D was not empty
  GoalProgress progress;               // towards goal_W
  std::uint64_t stalled_goals = 0;     // goals given up for no progress
};

// What the pipeline lends a strategy for one scan.
class GoalServices {
 public:
  virtual ~GoalServices() = default;
  virtual const mapping::Mapper& mapper() const = 0;
  virtual explorer::Explorer& explorer() = 0;
  virtual const ExplorationPipelineConfig& config() const = 0;
  virtual GoalState& goal() = 0;
  // D*+ path from p_W to goal_W on the shared cost layer: a repair of the
  // current search when same_goal, else a fresh search (with the pipeline's
  // fallbacks: layer rebuild, points before the goal on the line of sight).
  // False if refused or capped (plannerReason() says why).
  virtual bool planGoal(const Eigen::Vector3d& p_W, const Eigen::Vector3d& goal_W, bool same_goal,
                        planner::Path& path) = 0;
  virtual std::string plannerReason() const = 0;
  // The shared cost layer, built from the map if it is not yet (its clearance
  // test is the one D*+ plans with).
  virtual planner::CostMap& sharedCostLayer() = 0;
  // The top of the known map (the highest edge of a known cell), m; -inf for
  // an empty map. By default from the tree's bounds (a walk over its leaves);
  // the pipeline keeps it from each scan's changed cells instead.
  virtual double knownTop_m() const;
};

class GoalStrategy {
 public:
  virtual ~GoalStrategy() = default;
  virtual const char* name() const = 0;
  // One scan while exploring: r is the explorer's update of this scan
  // (frontiers, Alg. 2's D and I); fills out's goal, kind, path, counts, note.
  virtual void explore(GoalServices& s, const ExplorationInput& in, explorer::ExplorationResult& r,
                       ExplorationOutput& out) = 0;
  // A way home of the strategy's own, flown only when D*+ has none (the
  // graph-based planner's global graph); none by default.
  virtual std::optional<std::vector<Eigen::Vector3d>> homePath(GoalServices&, const Eigen::Vector3d& /*p_W*/,
                                                               const Eigen::Vector3d& /*home_W*/) {
    return std::nullopt;
  }
};

// The strategy of a plan's exploration.strategy name (mission::kStrategy*);
// nullptr for an unknown name (validatePlan refuses those first).
std::unique_ptr<GoalStrategy> makeGoalStrategy(const std::string& name, const ExplorationPipelineConfig& config);

// The rule every frontier strategy shares (goal_progress.hpp): a goal the
// vehicle has not come closer to for a while is given up, its frontier set
// aside as one the planner refused. True if it was (the caller chooses again).
bool setAsideIfStalled(GoalState& g, explorer::Explorer& ex, const ExplorationInput& in, ExplorationOutput& out);

}  // namespace mcq::autonomy
