#include "autonomy/exploration_pipeline.hpp"

#include <algorithm>

#include "autonomy/incremental_frontier_strategy.hpp"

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
  // D holds the frontiers in the field of view in the direction of travel
  // (Sec. 6): theta across, h_r up and down, and the sensor range R (Alg. 1's
  // R, the map's max range) out; unless the tuning sets a reach of its own.
  // Without it a leftover 90 m back down a tube already flown was "direct"
  // (docs/explorer.md, section 8).
  if (c.explorer.max_direct_distance_m <= 0.0) c.explorer.max_direct_distance_m = c.mapper.max_range_m;
  return c;
}
}  // namespace

ExplorationPipeline::ExplorationPipeline(const ExplorationPipelineConfig& config)
    : config_(withViewPointClearance(config)),
      mapper_(std::make_unique<mapping::Mapper>(config_.mapper)),
      strategy_(makeGoalStrategy(mission::kStrategyIncremental, config_)),
      explorer_ptr_(std::make_unique<explorer::Explorer>(config_.explorer)) {
  goal_.progress = GoalProgress(config_.goal_progress);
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
  view_cubes_.clear();
  view_centres_.clear();
  known_top_m_ = -std::numeric_limits<double>::infinity();
  makePlanners();  // the layer referred to the old map
  // A fresh strategy too (the graph-based one keeps graphs of the old map).
  std::unique_ptr<GoalStrategy> strategy = makeGoalStrategy(p.strategy, config_);
  if (strategy) strategy_ = std::move(strategy);
  goal_.has_goal = false;
  home_planned_ = false;
  home_path_length_m_ = -1.0;
  params_ = p;
}

std::size_t ExplorationPipeline::restoreMap(const std::string& path_bt,
                                           const std::optional<mission::ExplorationParams>& params) {
  if (params) applyParams(*params);
  const std::size_t cells = mapper_->restoreBinary(path_bt);
  home_due_ = true;
  return cells;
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

std::string ExplorationPipeline::plannerReason() const { return goal_planner_->lastStats().reason; }

planner::CostMap& ExplorationPipeline::sharedCostLayer() {
  // The same test as the planners' own first plan(): built from the whole
  // map, then kept up to date by run() with the changed cells.
  if (!cost_layer_->built() || cost_layer_->map() != &mapper_->tree()) cost_layer_->build(mapper_->tree());
  return *cost_layer_;
}

void ExplorationPipeline::trackViewCubes() {
  const int n = config_.view_cube_cells;
  if (n <= 0) return;
  const auto& tree = mapper_->tree();
  const double res = tree.getResolution();
  for (const auto& c : mapper_->changedCells()) {
    if (!c.occupied) continue;
    const std::uint64_t cx = c.key[0] / static_cast<unsigned>(n), cy = c.key[1] / static_cast<unsigned>(n),
                        cz = c.key[2] / static_cast<unsigned>(n);
    if (!view_cubes_.insert((cx << 32) | (cy << 16) | cz).second) continue;
    // The cube's first cell's centre, moved to the cube's centre.
    const octomap::OcTreeKey first(static_cast<octomap::key_type>(cx * static_cast<unsigned>(n)),
                                   static_cast<octomap::key_type>(cy * static_cast<unsigned>(n)),
                                   static_cast<octomap::key_type>(cz * static_cast<unsigned>(n)));
    const octomap::point3d p = tree.keyToCoord(first);
    const double shift = 0.5 * res * (n - 1);
    view_centres_.emplace_back(static_cast<float>(p.x() + shift), static_cast<float>(p.y() + shift),
                               static_cast<float>(p.z() + shift));
  }
}

ExplorationView ExplorationPipeline::makeView(const explorer::ExplorationResult& r) const {
  ExplorationView v;
  v.direct_count = r.num_direct;
  v.indirect_count = r.num_indirect;
  for (const auto& cc : explorer_ptr_->classified()) {
    auto& list = cc.direct ? v.direct_W : v.indirect_W;
    if (list.size() < ExplorationView::kMaxPoints) list.push_back(cc.cluster.view_point_W.cast<float>());
  }
  v.occupied_count = view_centres_.size();
  v.occupied_W.assign(view_centres_.begin(),
                      view_centres_.begin() + static_cast<long>(std::min(view_centres_.size(), ExplorationView::kMaxCubes)));
  if (config_.view_cube_cells > 0)
    v.cube_m = static_cast<float>(config_.view_cube_cells * mapper_->tree().getResolution());
  return v;
}

ExplorationOutput ExplorationPipeline::run(const ExplorationInput& in) {
  if (in.params && (!params_ || !(in.params->n_neighbours == params_->n_neighbours &&
                                  in.params->known_radius_m == params_->known_radius_m &&
                                  in.params->fov_h_rad == params_->fov_h_rad &&
                                  in.params->height_band_m == params_->height_band_m &&
                                  in.params->w_angle == params_->w_angle &&
                                  in.params->w_height == params_->w_height &&
                                  in.params->w_distance == params_->w_distance &&
                                  in.params->strategy == params_->strategy)))
    applyParams(*in.params);

  ExplorationOutput out;
  out.t_s = in.t_s;
  out.stalled_goals = goal_.stalled_goals;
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
  trackViewCubes();
  // Algorithm 1 runs on the changed cells only; the planners repair the same cells.
  changed_.clear();
  const auto& tree = mapper_->tree();
  for (const auto& c : mapper_->changedCells()) {
    changed_.push_back(c.key);
    known_top_m_ = std::max(known_top_m_, tree.keyToCoord(c.key[2]) + 0.5 * tree.getResolution());
  }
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
  if (in.view) out.view = makeView(r);

  out.frontiers_direct = r.num_direct;
  out.frontiers_indirect = r.num_indirect;
  out.explored_volume_m3 = mapper_->knownVolume_m3();

  updateHomePath(in, in.plan_home || home_due_);
  home_due_ = false;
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
    out.new_goal = goal_.kind != GoalKind::Home;
    if (home_path_W_.empty()) {
      out.note = "no path home yet: " + home_planner_->lastStats().reason;
      // The strategy's own way home, if it keeps one (the graph-based planner's global graph).
      if (auto p = strategy_->homePath(*this, in.p_W, in.home_W)) out.path_W = std::move(*p);
    }
    goal_.kind = GoalKind::Home;
    goal_.has_goal = false;
    return out;
  }
  if (!in.explore) {
    out.kind = GoalKind::None;
    goal_.kind = GoalKind::None;
    goal_.has_goal = false;
    return out;
  }
  strategy_->explore(*this, in, r, out);
  out.stalled_goals = goal_.stalled_goals;
  lap_ms(out.timing.goal_ms);
  goal_.kind = out.kind;
  return out;
}

}  // namespace mcq::autonomy
