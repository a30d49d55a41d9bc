#include "autonomy/exploration_pipeline.hpp"

#include <algorithm>

namespace mcq::autonomy {

const char* toString(GoalKind kind) {
  switch (kind) {
    case GoalKind::None: return "none";
    case GoalKind::Direct: return "direct";
    case GoalKind::Reposition: return "reposition";
    case GoalKind::Home: return "home";
  }
  return "?";
}

double pathLength_m(const std::vector<Eigen::Vector3d>& waypoints_W) {
  double len = 0.0;
  for (std::size_t i = 1; i < waypoints_W.size(); ++i) len += (waypoints_W[i] - waypoints_W[i - 1]).norm();
  return len;
}

namespace {
// A view point is a place for the vehicle: it gets the clearance the D*+ cost
// layer asks of a traversable cell (explorer/view_point.hpp says why).
ExplorationPipelineConfig withViewPointClearance(ExplorationPipelineConfig c) {
  c.explorer.view_point_clearance_m = c.planner.cost.vehicle_radius_m;
  return c;
}
}  // namespace

ExplorationPipeline::ExplorationPipeline(const ExplorationPipelineConfig& config)
    : config_(withViewPointClearance(config)),
      mapper_(std::make_unique<mapping::Mapper>(config_.mapper)),
      progress_(config_.goal_progress),
      explorer_ptr_(std::make_unique<explorer::Explorer>(config_.explorer)) {
  makePlanners();
}

void ExplorationPipeline::makePlanners() {
  // One cost layer for both searches: the risk layer and the cost cache are
  // built and updated once, and their memory is one layer's.
  cost_layer_ = std::make_shared<planner::CostMap>(config_.planner.cost);
  goal_planner_ = std::make_unique<planner::DStarPlus>(config_.planner, cost_layer_);
  home_planner_ = std::make_unique<planner::DStarPlus>(config_.planner, cost_layer_);
}

void ExplorationPipeline::countCap(const planner::DStarPlus& p, bool goal) {
  if (p.lastStats().result != planner::PlanResult::kExpansionCap) return;
  ++counters_.cap_hits;
  if (goal) ++counters_.goal_cap_hits;
}

bool ExplorationPipeline::goalPlan(const Eigen::Vector3d& p_W, const Eigen::Vector3d& goal_W,
                                   planner::Path& path) {
  ++counters_.goal_searches;
  const bool ok = goal_planner_->plan(mapper_->tree(), p_W, goal_W, path);
  countCap(*goal_planner_, true);
  return ok;
}

void ExplorationPipeline::applyParams(const mission::ExplorationParams& p) {
  // The plan's parameters of Algorithms 1, 2 and Eq. 3.
  auto& e = config_.explorer;
  e.detector.min_unknown_neighbours = p.n_neighbours;
  e.detector.known_radius_m = p.known_radius_m;
  e.fov_theta_rad = p.fov_h_rad;
  e.max_height_diff_m = p.height_band_m;
  e.w_alpha = p.w_angle;
  e.w_height = p.w_height;
  e.w_distance = p.w_distance;
  explorer_ptr_ = std::make_unique<explorer::Explorer>(e);
  // A fresh explorer has not seen the cells mapped so far: start the map
  // afresh too, so every cell goes through Algorithm 1 (before take-off this
  // loses a few scans of the pad).
  mapper_ = std::make_unique<mapping::Mapper>(config_.mapper);
  makePlanners();  // the layer referred to the old map
  has_goal_ = false;
  home_planned_ = false;
  home_path_length_m_ = -1.0;
  params_ = p;
}

void ExplorationPipeline::updateHomePath(const ExplorationInput& in, bool force) {
  if (!force && config_.home_path_every_scans > 1 && scans_ % static_cast<std::uint64_t>(config_.home_path_every_scans) != 0)
    return;
  planner::Path path;
  bool ok;
  if (!home_planned_ || (in.home_W - home_W_).norm() > 1e-6) {
    // D* Lite searches from the goal: rooted at home, each later call only
    // repairs what the vehicle's motion and the new cells changed.
    ++counters_.home_searches;
    ok = home_planner_->plan(mapper_->tree(), in.p_W, in.home_W, path);
    home_planned_ = ok;
    home_W_ = in.home_W;
  } else {
    ++counters_.home_repairs;
    ok = home_planner_->replan(in.p_W, path);
    home_planned_ = ok;  // a failed repair: a fresh search next time
  }
  // A search that hit the work bound goes on where it stopped at the next
  // call (its queue stays valid): the search home spans the whole explored
  // tube, and starting it afresh after each capped call never finished it
  // (44 capped fresh searches in a row at the start of homing in the default tube).
  if (home_planner_->lastStats().result == planner::PlanResult::kExpansionCap) home_planned_ = true;
  countCap(*home_planner_, false);
  if (ok) {
    home_path_W_ = path.waypoints_W;
    home_path_length_m_ = pathLength_m(home_path_W_);
  }
}

namespace {
bool insideShrunk(const mission::Geofence& g, const Eigen::Vector3d& p_W, double margin_m) {
  return (p_W.array() >= g.min_W.array() + margin_m).all() && (p_W.array() <= g.max_W.array() - margin_m).all();
}
}  // namespace

bool ExplorationPipeline::clusterNear(const Eigen::Vector3d& p_W, double radius_m) const {
  for (const auto& c : explorer_ptr_->classified())
    if ((c.cluster.view_point_W - p_W).norm() < radius_m) return true;
  return false;
}

bool ExplorationPipeline::planGoal(const Eigen::Vector3d& p_W, const Eigen::Vector3d& goal_W, bool same_goal,
                                   planner::Path& path) {
  const auto result = [this] { return goal_planner_->lastStats().result; };
  if (same_goal) {
    ++counters_.goal_repairs;
    const bool ok = goal_planner_->replan(p_W, path);
    countCap(*goal_planner_, true);
    if (ok) return true;
  }
  if (goalPlan(p_W, goal_W, path)) return true;
  // A search that hit its work bound is given up for this frontier (the
  // caller marks it inaccessible until the map around it changes): carrying
  // it on scan after scan lets the search and its cost cache grow without
  // bound in a large map.
  if (result() == planner::PlanResult::kExpansionCap) return false;
  auto& layer = goal_planner_->costMap();
  if (result() == planner::PlanResult::kGoalInvalid && layer.validPoint(goal_W) &&
      !layer.inBound(layer.cellOf(goal_W))) {
    // The layer's search bound grows with the reported changes; a goal still
    // outside it (map changes not reported) needs a rebuild. Only then: a
    // rebuild of the shared layer also restarts the home search.
    goal_planner_->resetMap();
    if (goalPlan(p_W, goal_W, path)) return true;
    if (result() == planner::PlanResult::kExpansionCap) return false;
  }
  // A view point right at the edge of the known space (or close to a wall)
  // may have no traversable cell within the snap radius: aim at the points
  // before it on the line of sight instead.
  const Eigen::Vector3d back = p_W - goal_W;
  const double len = back.norm();
  for (double d : {1.5, 3.0}) {
    if (len <= d + 1.0) break;
    if (goalPlan(p_W, goal_W + back / len * d, path)) return true;
    if (result() == planner::PlanResult::kExpansionCap) return false;
  }
  return false;
}

void ExplorationPipeline::explore(const ExplorationInput& in, explorer::ExplorationResult& r,
                                  ExplorationOutput& out) {
  // Alg. 2 declares a dead end when D is empty. A single scan's D can be
  // empty for reasons that pass within a scan or two (the direction of travel
  // swinging while the vehicle turns, the frontier it flies to just seen,
  // cells of the lidar's vertical blind zone close by): measured in the
  // straight tube, the phase flipped explore <-> reposition every 0.1-0.5 s.
  // So a dead end is confirmed only when D stays empty for
  // dead_end_confirm_s; until then the vehicle keeps its direct goal while
  // that goal is still a frontier and not reached.
  if (r.kind == explorer::GoalKind::Direct) last_direct_t_s_ = in.t_s;
  // The goal flown has not come closer for a while (goal_progress.hpp): set
  // its frontier aside and choose again, as for a goal the planner refuses.
  if (has_goal_ && progress_.stalled(in.t_s, (in.p_W - goal_W_).norm())) {
    out.goal_stalled = true;
    out.stalled_goal_W = goal_W_;
    ++stalled_goals_;
    explorer_ptr_->markInaccessible(goal_W_);
    has_goal_ = false;
    progress_.stop();
    explorer_ptr_->classifyAndSelect(*mapper_, in.p_W, in.v_fwd_W, r);
    out.frontiers_direct = r.num_direct;
    out.frontiers_indirect = r.num_indirect;
    if (r.kind == explorer::GoalKind::Direct) last_direct_t_s_ = in.t_s;
  }
  const explorer::ExplorationResult selected = r;
  bool kept_direct = false;
  if (r.kind == explorer::GoalKind::Reposition && goal_kind_ == GoalKind::Direct && has_goal_ &&
      in.t_s - last_direct_t_s_ < config_.dead_end_confirm_s &&
      (in.p_W - goal_W_).norm() > config_.reposition_reached_m &&
      clusterNear(goal_W_, config_.explorer.cluster_size_m)) {
    r.kind = explorer::GoalKind::Direct;
    r.goal_W = goal_W_;
    kept_direct = true;
  }
  // A global re-position is a commitment: keep flying to its frontier while
  // it is still a frontier and no directly accessible one has appeared, or
  // the choice by Eq. 3 flips between clusters as the vehicle moves and it
  // goes nowhere.
  if (r.kind == explorer::GoalKind::Reposition && goal_kind_ == GoalKind::Reposition && has_goal_ &&
      (in.p_W - goal_W_).norm() > config_.reposition_reached_m &&
      clusterNear(goal_W_, config_.explorer.cluster_size_m)) {
    r.goal_W = goal_W_;
  }
  // A goal the planner cannot reach, or outside the plan's geofence, is
  // marked inaccessible and the next best one is tried, a few times per scan
  // at most (bounded work).
  for (int attempt = 0; attempt < 4; ++attempt) {
    if (r.kind == explorer::GoalKind::None) {
      out.kind = GoalKind::None;
      out.no_reachable_frontier = true;
      out.note = r.num_clusters == 0 ? "no frontier left" : "no reachable frontier left";
      has_goal_ = false;
      return;
    }
    if (in.geofence && in.geofence->enabled && !insideShrunk(*in.geofence, r.goal_W, config_.geofence_margin_m)) {
      explorer_ptr_->markInaccessible(r.cluster_id);
      explorer_ptr_->classifyAndSelect(*mapper_, in.p_W, in.v_fwd_W, r);
      out.frontiers_direct = r.num_direct;
      out.frontiers_indirect = r.num_indirect;
      continue;
    }
    const bool same_goal = has_goal_ && (r.goal_W - goal_W_).norm() < config_.goal_change_m;
    planner::Path path;
    if (planGoal(in.p_W, r.goal_W, same_goal, path) && !path.waypoints_W.empty()) {
      out.kind = r.kind == explorer::GoalKind::Direct ? GoalKind::Direct : GoalKind::Reposition;
      out.goal_W = r.goal_W;
      out.path_W = std::move(path.waypoints_W);
      out.new_goal = !same_goal;
      if (!same_goal) {
        goal_W_ = r.goal_W;
        progress_.start(in.t_s, (in.p_W - goal_W_).norm());
      }
      has_goal_ = true;
      return;
    }
    if (kept_direct) {
      // The kept goal is no longer reachable: take Alg. 2's choice after all
      // (the kept goal's cluster is not the one r names, so nothing is marked).
      r = selected;
      kept_direct = false;
      has_goal_ = false;
      continue;
    }
    out.note = std::string("frontier refused by the planner: ") + goal_planner_->lastStats().reason;
    explorer_ptr_->markInaccessible(r.cluster_id);
    has_goal_ = false;
    explorer_ptr_->classifyAndSelect(*mapper_, in.p_W, in.v_fwd_W, r);
    out.frontiers_direct = r.num_direct;
    out.frontiers_indirect = r.num_indirect;
  }
  out.kind = GoalKind::None;  // tried enough for this scan; the next scan goes on
}

ExplorationOutput ExplorationPipeline::run(const ExplorationInput& in) {
  if (in.params && (!params_ || !(in.params->n_neighbours == params_->n_neighbours &&
                                  in.params->known_radius_m == params_->known_radius_m &&
                                  in.params->fov_h_rad == params_->fov_h_rad &&
                                  in.params->height_band_m == params_->height_band_m &&
                                  in.params->w_angle == params_->w_angle &&
                                  in.params->w_height == params_->w_height &&
                                  in.params->w_distance == params_->w_distance)))
    applyParams(*in.params);

  ExplorationOutput out;
  out.t_s = in.t_s;
  out.stalled_goals = stalled_goals_;
  ++scans_;

  // Part timing for the record only (config_.stopwatch_s from the process layer).
  const auto& watch = config_.stopwatch_s;
  double t_mark = watch ? watch() : 0.0;
  const auto lap_ms = [&](double& part_ms) {
    if (!watch) return;
    const double t = watch();
    part_ms += 1e3 * (t - t_mark);
    t_mark = t;
  };
  mapper_->insertScan(in.points_W, in.origin_W);
  lap_ms(out.timing.map_ms);
  // Algorithm 1 runs on the changed cells only; the planners repair the same cells.
  changed_.clear();
  for (const auto& c : mapper_->changedCells()) changed_.push_back(c.key);
  // The shared cost layer is updated once; each planner repairs its search
  // on the changed cells (cheap without a search). Before the first plan the
  // layer is not built: the first plan() builds it from the whole map.
  if (cost_layer_->built() && cost_layer_->map() == &mapper_->tree()) {
    cost_changed_.clear();
    cost_layer_->update(changed_, cost_changed_);
    goal_planner_->costsChanged(cost_changed_);
    home_planner_->costsChanged(cost_changed_);
  }
  lap_ms(out.timing.cost_layer_ms);
  // Explorer::update in its two halves, timed apart.
  explorer::ExplorationResult r;
  r.t_s = in.t_s;
  explorer_ptr_->updateFrontiers(*mapper_, in.p_W, r);
  lap_ms(out.timing.frontiers_ms);
  explorer_ptr_->classifyAndSelect(*mapper_, in.p_W, in.v_fwd_W, r);
  lap_ms(out.timing.classify_ms);
  mapper_->resetChangeDetection();

  out.frontiers_direct = r.num_direct;
  out.frontiers_indirect = r.num_indirect;
  out.explored_volume_m3 = mapper_->knownVolume_m3();

  updateHomePath(in, in.plan_home);
  lap_ms(out.timing.home_ms);
  counters_.layer_bytes = cost_layer_->memoryBytes();
  counters_.search_bytes = goal_planner_->searchBytes() + home_planner_->searchBytes();
  counters_.max_layer_bytes = std::max(counters_.max_layer_bytes, counters_.layer_bytes);
  counters_.max_search_bytes = std::max(counters_.max_search_bytes, counters_.search_bytes);
  out.home_path_length_m = home_path_length_m_;
  out.planner = counters_;

  if (in.plan_home) {
    out.kind = GoalKind::Home;
    out.goal_W = in.home_W;
    out.path_W = home_path_W_;
    out.new_goal = goal_kind_ != GoalKind::Home;
    if (home_path_W_.empty()) out.note = "no path home yet: " + home_planner_->lastStats().reason;
    goal_kind_ = GoalKind::Home;
    has_goal_ = false;
    return out;
  }
  if (!in.explore) {
    out.kind = GoalKind::None;
    goal_kind_ = GoalKind::None;
    has_goal_ = false;
    return out;
  }
  explore(in, r, out);
  out.stalled_goals = stalled_goals_;
  lap_ms(out.timing.goal_ms);
  goal_kind_ = out.kind;
  return out;
}

}  // namespace mcq::autonomy
