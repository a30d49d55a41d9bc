#pragma once
// The exploration step of the paper's autonomy framework (Sec. 6.1, Fig. 7):
// scan -> OctoMap (mapping) -> frontiers on the changed cells (Alg. 1) ->
// classification into D and I (Alg. 2) -> goal (least alpha in D, else
// Eq. 3 in I: a re-position) -> D*+ path to it. The goal choice is the plan's
// exploration.strategy (goal_strategy.hpp: the paper's, or one of the two
// baselines of docs/baselines.md); everything else here is shared by all
// three. Also keeps a D*+ search
// rooted at home, whose path length prices the energy-aware return. Both
// D*+ planners search one shared cost layer (one map, one risk layer, one
// fixed-size cost cache), updated once per scan.
//
// One call per scan, on the flight process's worker thread; the control loop
// never touches these objects, it only receives the Output.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "autonomy/goal_progress.hpp"
#include "autonomy/goal_strategy.hpp"
#include "autonomy/graph_based_strategy.hpp"
#include "autonomy/nearest_frontier_strategy.hpp"
#include "explorer/explorer.hpp"
#include "mission/plan.hpp"
#include "mapping/mapper.hpp"
#include "planner/dstar_plus.hpp"

namespace mcq::autonomy {

struct ExplorationPipelineConfig {
  mapping::MapperConfig mapper;
  explorer::ExplorerConfig explorer;
  planner::DStarPlus::Config planner;
  // A goal closer than this to the current one is the same goal: D*+ repairs
  // its search instead of starting a new one (the least-alpha goal drifts
  // ahead a little with every scan).
  double goal_change_m = 3.0;
  int home_path_every_scans = 10;   // re-price the way home every this many scans (1 s)
  double reposition_reached_m = 1.5;  // a re-position goal is kept until this close
  // A dead end (D empty after Alg. 2; Sec. 6) must last this long before a global
  // re-position replaces the current direct goal, s (0 = at the first empty D).
  double dead_end_confirm_s = 1.0;
  double geofence_margin_m = 1.0;     // goals stay this far inside the geofence
  GoalProgressConfig goal_progress;   // a goal not come closer to is given up (goal_progress.hpp)
  NearestFrontierConfig nearest;      // strategy nearest_frontier (docs/baselines.md)
  GraphBasedConfig graph;             // strategy graph_based (docs/baselines.md)
  // The live view's coarse map (ExplorationView::occupied_W): cubes of this
  // many map cells a side, kept from every scan's changed cells; 0: none kept.
  // A copy for the ground only: nothing the step decides reads it.
  int view_cube_cells = 4;
  // Optional: the process layer supplies a clock (s; wall or thread CPU) to time the
  // step's parts for the performance record (ExplorationOutput::timing);
  // never a decision. The library reads no clock itself.
  std::function<double()> stopwatch_s;
};

// Time of each part of one step in the stopwatch's time, ms (all 0 without a
// stopwatch; the flight process gives the worker thread's CPU clock).
struct StepTiming {
  double map_ms = 0.0;         // scan insertion into the OctoMap
  double cost_layer_ms = 0.0;  // D*+ cost layer update and both planners' repair of changed costs
  double frontiers_ms = 0.0;   // Alg. 1 on the changed cells + frontier store (Explorer::updateFrontiers)
  double classify_ms = 0.0;    // Alg. 2 + selection (Explorer::classifyAndSelect)
  double home_ms = 0.0;        // D*+ path home
  double goal_ms = 0.0;        // D*+ path to the goal (with re-selections after refusals)
};

struct ExplorationInput {
  double t_s = 0.0;                            // scan stamp
  std::vector<Eigen::Vector3f> points_W;       // scan in the world frame
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  // sensor origin
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();       // vehicle position
  Eigen::Vector3d v_fwd_W = Eigen::Vector3d::UnitX();  // direction of travel (paper Eq. 2)
  bool explore = true;                         // false: map only (take-off, homing, landing)
  bool plan_home = false;                      // homing: the goal is home
  Eigen::Vector3d home_W = Eigen::Vector3d::Zero();
  // The mission plan's exploration parameters (n, r, theta, h_r, weights);
  // when they differ from the pipeline's, it starts afresh with them (this
  // happens before take-off, when a plan is accepted).
  std::optional<mission::ExplorationParams> params;
  // The plan's geofence: frontiers outside it (shrunk by a margin) are not goals.
  std::optional<mission::Geofence> geofence;
  // Fill ExplorationOutput::view: a copy of the frontier sets and the coarse
  // map for the live view (docs/foxglove.md). Changes nothing the step decides.
  bool view = false;
};

// A read-only copy of what one step holds, for the ground's live view
// (mcq_ground view, docs/foxglove.md). Lists are capped at kMaxPoints
// (frontiers) and kMaxCubes (map); the counts say how many there were.
struct ExplorationView {
  static constexpr std::size_t kMaxPoints = 4096;
  static constexpr std::size_t kMaxCubes = 262144;
  std::vector<Eigen::Vector3f> direct_W;    // view points of the clusters in D, m
  std::vector<Eigen::Vector3f> indirect_W;  // view points of the clusters in I, m
  std::size_t direct_count = 0;             // |D|
  std::size_t indirect_count = 0;           // |I|
  // Centres of the cubes of view_cube_cells map cells a side that have held an
  // occupied map cell so far, in the order they were first seen, m.
  std::vector<Eigen::Vector3f> occupied_W;
  std::size_t occupied_count = 0;
  float cube_m = 0.0f;                      // edge of a cube, m (0: no coarse map kept)
};

// Planner work and memory over the mission (cumulative since construction).
struct PlannerCounters {
  std::uint64_t goal_searches = 0;    // plan() calls of the goal planner (new goals, retries)
  std::uint64_t goal_repairs = 0;     // replan() calls of the goal planner
  std::uint64_t home_searches = 0;
  std::uint64_t home_repairs = 0;
  std::uint64_t cap_hits = 0;         // calls (goal or home) that hit max_expansions
  std::uint64_t goal_cap_hits = 0;    // of which goal planner: the frontier was set aside
  std::size_t layer_bytes = 0;        // shared cost layer now (occupied set, risk layer, cache)
  std::size_t search_bytes = 0;       // both searches now (nodes, queues, scratch)
  std::size_t max_layer_bytes = 0;    // maxima over the mission
  std::size_t max_search_bytes = 0;
};

struct ExplorationOutput {
  double t_s = 0.0;
  GoalKind kind = GoalKind::None;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> path_W;   // empty: no path
  bool new_goal = false;                 // goal differs from the previous output's
  bool no_reachable_frontier = false;    // D and I empty or all inaccessible
  std::size_t frontiers_direct = 0;      // |D|
  std::size_t frontiers_indirect = 0;    // |I|
  double explored_volume_m3 = 0.0;       // known volume of the map
  double home_path_length_m = -1.0;      // < 0: not known yet
  PlannerCounters planner;               // cumulative planner work, memory now (before this scan's goal search)
  StepTiming timing;                     // where this step's time went (with a stopwatch)
  std::string note;                      // why there is no goal / path
  bool goal_stalled = false;             // this step gave up the goal flown: no progress towards it
  Eigen::Vector3d stalled_goal_W = Eigen::Vector3d::Zero();  // which
  std::uint64_t stalled_goals = 0;       // goals given up for no progress, since construction
  // Non-empty: the step threw (e.g. parameters a library refused); nothing
  // else of this output is valid and the flight treats it as "no reachable
  // frontier" (home), never as a crash.
  std::string error;
  // With ExplorationInput::view: the copy for the live view.
  std::optional<ExplorationView> view;
};

class ExplorationPipeline : private GoalServices {
 public:
  explicit ExplorationPipeline(const ExplorationPipelineConfig& config);
  ExplorationOutput run(const ExplorationInput& in);

  const mapping::Mapper& mapper() const override { return *mapper_; }
  const PlannerCounters& plannerCounters() const { return counters_; }
  const planner::CostMap& costLayer() const { return *cost_layer_; }
  bool writeMap(const std::string& path_bt) const { return mapper_->writeBinary(path_bt); }
  // A restarted flight's map (mapping::Mapper::restoreBinary), after the
  // plan's parameters if any (which would otherwise start the map afresh at
  // the next scan). The next run() takes in the whole map (frontiers, cost
  // layer) and prices the way home at once. Returns the known cells; throws
  // std::runtime_error naming the file.
  std::size_t restoreMap(const std::string& path_bt, const std::optional<mission::ExplorationParams>& params);
  // The goal strategy flown (the plan's exploration.strategy; the paper's before a plan).
  const char* strategyName() const { return strategy_->name(); }

 private:
  // GoalServices, lent to the strategy.
  explorer::Explorer& explorer() override { return *explorer_ptr_; }
  const ExplorationPipelineConfig& config() const override { return config_; }
  GoalState& goal() override { return goal_; }
  bool planGoal(const Eigen::Vector3d& p_W, const Eigen::Vector3d& goal_W, bool same_goal,
                planner::Path& path) override;
  std::string plannerReason() const override;
  planner::CostMap& sharedCostLayer() override;
  double knownTop_m() const override { return known_top_m_; }

  void applyParams(const mission::ExplorationParams& params);
  void makePlanners();
  bool goalPlan(const Eigen::Vector3d& p_W, const Eigen::Vector3d& goal_W, planner::Path& path);
  void countCap(const planner::DStarPlus& p, bool goal);
  void updateHomePath(const ExplorationInput& in, bool force);
  void trackViewCubes();
  ExplorationView makeView(const explorer::ExplorationResult& r) const;

  ExplorationPipelineConfig config_;
  std::unique_ptr<mapping::Mapper> mapper_;
  std::shared_ptr<planner::CostMap> cost_layer_;       // shared by both planners
  std::vector<planner::CellIndex> cost_changed_;       // cells the layer update changed
  PlannerCounters counters_;
  std::unique_ptr<planner::DStarPlus> goal_planner_;   // rooted at the current goal
  std::unique_ptr<planner::DStarPlus> home_planner_;   // rooted at home
  GoalState goal_;
  std::unique_ptr<GoalStrategy> strategy_;
  bool home_planned_ = false;
  bool home_due_ = false;  // restored: the way home is priced at the next scan
  Eigen::Vector3d home_W_ = Eigen::Vector3d::Zero();
  double home_path_length_m_ = -1.0;
  std::uint64_t scans_ = 0;
  // Highest edge of a known cell: cells never become unknown again, so the
  // maximum over every scan's changed cells (-inf before the first).
  double known_top_m_ = -std::numeric_limits<double>::infinity();
  std::vector<octomap::OcTreeKey> changed_;
  std::vector<Eigen::Vector3d> home_path_W_;
  std::optional<mission::ExplorationParams> params_;
  std::unique_ptr<explorer::Explorer> explorer_ptr_;
  // The live view's coarse map: packed cube keys seen, their centres in order.
  std::unordered_set<std::uint64_t> view_cubes_;
  std::vector<Eigen::Vector3f> view_centres_;
};

// Length of a polyline, m.
double pathLength_m(const std::vector<Eigen::Vector3d>& waypoints_W);

}  // namespace mcq::autonomy
