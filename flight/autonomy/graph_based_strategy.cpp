#include "autonomy/graph_based_strategy.hpp"

#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/incremental_frontier_strategy.hpp"
#include "explorer/cell_state.hpp"

namespace mcq::autonomy {

namespace {

// The flight's map for the graph planner: one scan's OctoMap and cost layer.
class FlightMapView final : public gbplanner::MapView {
 public:
  FlightMapView(const octomap::OcTree& tree, planner::CostMap& layer) : tree_(tree), reader_(tree), layer_(layer) {}
  double resolution() const override { return tree_.getResolution(); }
  gbplanner::Occupancy state(const Eigen::Vector3d& p_W) override {
    octomap::OcTreeKey k;
    if (!tree_.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), k)) return gbplanner::Occupancy::Unknown;
    switch (reader_.state(k)) {
      case explorer::CellState::Free: return gbplanner::Occupancy::Free;
      case explorer::CellState::Occupied: return gbplanner::Occupancy::Occupied;
      default: return gbplanner::Occupancy::Unknown;
    }
  }
  bool fits(const Eigen::Vector3d& p_W) override {
    if (!layer_.validPoint(p_W) || state(p_W) != gbplanner::Occupancy::Free) return false;
    return layer_.traversable(layer_.cellOf(p_W));
  }

 private:
  const octomap::OcTree& tree_;
  explorer::CellStateReader reader_;
  planner::CostMap& layer_;
};

}  // namespace

GraphBasedStrategy::GraphBasedStrategy(const GraphBasedConfig& config) : config_(config), planner_(config.planner) {}

std::optional<std::vector<Eigen::Vector3d>> GraphBasedStrategy::homePath(GoalServices&, const Eigen::Vector3d& p_W,
                                                                         const Eigen::Vector3d& home_W) {
  return planner_.pathHome(p_W, home_W);
}

void GraphBasedStrategy::explore(GoalServices& s, const ExplorationInput& in, explorer::ExplorationResult&,
                                 ExplorationOutput& out) {
  const ExplorationPipelineConfig& config = s.config();
  GoalState& g = s.goal();
  FlightMapView view(s.mapper().tree(), s.sharedCostLayer());
  planner_.addOdometry(view, in.p_W);
  if (g.has_goal && g.progress.stalled(in.t_s, (in.p_W - g.goal_W).norm())) {
    out.goal_stalled = true;
    out.stalled_goal_W = g.goal_W;
    ++g.stalled_goals;
    g.has_goal = false;
    g.progress.stop();
  }
  // The goal flown is kept until the vehicle is near it (local: the next
  // iteration is triggered path_end_dist_m before its end, as GBPlanner's
  // planner interface does; global: until reached).
  if (g.has_goal) {
    const double keep_m = mode_ == GoalKind::Reposition ? config.reposition_reached_m : config_.path_end_dist_m;
    if ((in.p_W - g.goal_W).norm() > keep_m) {
      planner::Path path;
      if (s.planGoal(in.p_W, g.goal_W, true, path) && !path.waypoints_W.empty()) {
        out.kind = mode_;
        out.goal_W = g.goal_W;
        out.path_W = std::move(path.waypoints_W);
        return;
      }
      out.note = std::string("goal refused by the planner: ") + s.plannerReason();
    }
    g.has_goal = false;
  }
  const double ceiling_m = goalCeiling_m(s.mapper(), config.planner.cost.vehicle_radius_m);
  const auto inside = [&](const Eigen::Vector3d& p) {
    if (p.z() > ceiling_m) return false;
    return !(in.geofence && in.geofence->enabled) || insideShrunk(*in.geofence, p, config.geofence_margin_m);
  };
  if (exploring_dir_W_.squaredNorm() == 0.0) exploring_dir_W_ = in.v_fwd_W;
  const auto fly = [&](const Eigen::Vector3d& goal_W, GoalKind kind) {
    planner::Path path;
    if (!s.planGoal(in.p_W, goal_W, false, path) || path.waypoints_W.empty()) {
      out.kind = GoalKind::None;
      out.note = std::string("graph goal refused by the planner: ") + s.plannerReason();
      return false;
    }
    mode_ = kind;
    out.kind = kind;
    out.goal_W = goal_W;
    out.path_W = std::move(path.waypoints_W);
    out.new_goal = true;
    g.goal_W = goal_W;
    g.has_goal = true;
    g.progress.start(in.t_s, (in.p_W - goal_W).norm());
    return true;
  };
  if (!planner_.localExhausted()) {
    ++local_iterations_;
    const gbplanner::LocalPlan lp = planner_.planLocal(view, in.p_W, exploring_dir_W_, inside);
    if (lp.ok) {
      if (fly(lp.goal_W, GoalKind::Direct)) exploring_dir_W_ = lp.goal_W - in.p_W;
      return;
    }
    if (!planner_.localExhausted()) {
      out.kind = GoalKind::None;
      out.note = "graph: no path of positive gain (" + std::to_string(lp.vertices) + " vertices)";
      return;
    }
  }
  ++global_iterations_;
  const auto target = planner_.planGlobal(view, in.p_W);
  if (!target) {
    out.kind = GoalKind::None;
    out.no_reachable_frontier = true;
    out.note = "graph: no frontier vertex left in the global graph";
    return;
  }
  if (fly(target->p_W, GoalKind::Reposition) && target->path_W.size() >= 2)
    exploring_dir_W_ = target->p_W - target->path_W[target->path_W.size() - 2];
}

}  // namespace mcq::autonomy
