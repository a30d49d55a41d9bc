#include "autonomy/nearest_frontier_strategy.hpp"

#include <algorithm>
#include <limits>

#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/incremental_frontier_strategy.hpp"

namespace mcq::autonomy {

void NearestFrontierStrategy::explore(GoalServices& s, const ExplorationInput& in, explorer::ExplorationResult& r,
                                      ExplorationOutput& out) {
  const ExplorationPipelineConfig& config = s.config();
  explorer::Explorer& ex = s.explorer();
  const mapping::Mapper& mapper = s.mapper();
  GoalState& g = s.goal();
  const auto reclassify = [&] {
    ex.classifyAndSelect(mapper, in.p_W, in.v_fwd_W, r);
    out.frontiers_direct = r.num_direct;
    out.frontiers_indirect = r.num_indirect;
  };
  // A goal not come closer to is set aside, as for the paper's method.
  if (g.has_goal && g.progress.stalled(in.t_s, (in.p_W - g.goal_W).norm())) {
    out.goal_stalled = true;
    out.stalled_goal_W = g.goal_W;
    ++g.stalled_goals;
    ex.markInaccessible(g.goal_W);
    g.has_goal = false;
    g.progress.stop();
    reclassify();
  }
  // The goal flown is kept while it is still a frontier and not reached.
  if (g.has_goal && (in.p_W - g.goal_W).norm() > config.reposition_reached_m &&
      clusterNear(ex, g.goal_W, config.explorer.cluster_size_m)) {
    planner::Path path;
    if (s.planGoal(in.p_W, g.goal_W, true, path) && !path.waypoints_W.empty()) {
      out.kind = goal_kind_;
      out.goal_W = g.goal_W;
      out.path_W = std::move(path.waypoints_W);
      return;
    }
    out.note = std::string("frontier refused by the planner: ") + s.plannerReason();
    ex.markInaccessible(g.goal_W);
    reclassify();
  }
  g.has_goal = false;

  // Candidates: every classified frontier (D and I), nearest first.
  struct Candidate {
    std::size_t index;
    double bound_m;  // straight-line distance: no path is shorter
  };
  std::vector<Candidate> cands;
  const auto& classified = ex.classified();
  for (std::size_t i = 0; i < classified.size(); ++i) {
    const auto& cc = classified[i];
    if (in.geofence && in.geofence->enabled &&
        !insideShrunk(*in.geofence, cc.cluster.view_point_W, config.geofence_margin_m)) {
      ex.markInaccessible(cc.cluster.id);
      continue;
    }
    cands.push_back({i, (cc.cluster.view_point_W - in.p_W).norm()});
  }
  if (cands.empty()) {
    out.kind = GoalKind::None;
    out.no_reachable_frontier = true;
    out.note = r.num_clusters == 0 ? "no frontier left" : "no reachable frontier left";
    return;
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const Candidate& a, const Candidate& b) { return a.bound_m < b.bound_m; });
  double best_len = std::numeric_limits<double>::infinity();
  std::size_t best = cands.size(), last_searched = cands.size();
  planner::Path best_path;
  int searches = 0;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    if (cands[k].bound_m >= best_len) break;  // no path to this one or any later one is shorter
    if (searches >= config_.max_searches_per_scan) break;
    const auto& cc = classified[cands[k].index];
    planner::Path path;
    ++searches;
    last_searched = k;
    if (s.planGoal(in.p_W, cc.cluster.view_point_W, false, path) && !path.waypoints_W.empty()) {
      const double len = pathLength_m(path.waypoints_W);
      if (len < best_len) {
        best_len = len;
        best = k;
        best_path = std::move(path);
      }
    } else {
      out.note = std::string("frontier refused by the planner: ") + s.plannerReason();
      ex.markInaccessible(cc.cluster.id);
    }
  }
  if (best == cands.size()) {
    out.kind = GoalKind::None;  // none confirmed this scan; the next scan goes on
    return;
  }
  const explorer::ClassifiedCluster chosen = classified[cands[best].index];
  // The goal planner's search must be the one rooted at the goal flown (the
  // next scans repair it).
  if (best != last_searched) {
    planner::Path again;
    if (!s.planGoal(in.p_W, chosen.cluster.view_point_W, false, again) || again.waypoints_W.empty()) {
      out.kind = GoalKind::None;
      return;
    }
    best_path = std::move(again);
  }
  goal_kind_ = chosen.direct ? GoalKind::Direct : GoalKind::Reposition;
  out.kind = goal_kind_;
  out.goal_W = chosen.cluster.view_point_W;
  out.path_W = std::move(best_path.waypoints_W);
  out.new_goal = true;
  g.goal_W = out.goal_W;
  g.has_goal = true;
  g.progress.start(in.t_s, (in.p_W - g.goal_W).norm());
}

}  // namespace mcq::autonomy
