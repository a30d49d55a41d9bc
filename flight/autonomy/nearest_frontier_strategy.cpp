#include "autonomy/nearest_frontier_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/incremental_frontier_strategy.hpp"
#include "map_core/hash_map.hpp"

namespace mcq::autonomy {

std::vector<double> pathCostsFrom(planner::CostMap& layer, const Eigen::Vector3d& p_W, double snap_radius_m,
                                  const std::vector<planner::CellIndex>& targets, std::size_t max_expansions,
                                  bool& capped) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> out(targets.size(), kInf);
  capped = false;
  planner::CellIndex start;
  if (targets.empty() || !layer.validPoint(p_W) || !layer.snap(layer.cellOf(p_W), snap_radius_m, start)) return out;
  // Which targets sit in a cell (several view points may share one).
  map_core::HashMap<std::uint32_t> first_target(2 * targets.size() + 16);
  std::vector<std::uint32_t> next_target(targets.size(), ~0u);
  for (std::uint32_t i = 0; i < targets.size(); ++i) {
    auto [slot, fresh] = first_target.insert(planner::packCell(targets[i]), i);
    if (!fresh) {
      next_target[i] = *slot;
      *slot = i;
    }
  }
  std::size_t left = targets.size();
  map_core::HashMap<double> g(1 << 14);
  using Item = std::pair<double, std::uint64_t>;  // ties: the lower packed cell first (deterministic)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g.insert(planner::packCell(start), 0.0);
  open.emplace(0.0, planner::packCell(start));
  std::size_t expanded = 0;
  while (!open.empty() && left > 0) {
    const auto [d, key] = open.top();
    open.pop();
    if (d > *g.find(key)) continue;
    if (const std::uint32_t* t = first_target.find(key))
      for (std::uint32_t i = *t; i != ~0u; i = next_target[i])
        if (!std::isfinite(out[i])) {
          out[i] = d;
          --left;
        }
    if (++expanded > max_expansions) {
      capped = true;
      break;
    }
    const planner::CellIndex c = planner::unpackCell(key);
    const double cost_c = layer.cost(c);
    for (const planner::Neighbour& n : planner::neighbours26()) {
      const planner::CellIndex q = c + n.d;
      const double cost_q = layer.cost(q);
      if (cost_q == planner::CostMap::kInf) continue;
      const double nd = d + layer.edgeCost(c, cost_c, q, cost_q);
      auto [slot, fresh] = g.insert(planner::packCell(q), nd);
      if (!fresh) {
        if (nd >= *slot) continue;
        *slot = nd;
      }
      open.emplace(nd, planner::packCell(q));
    }
  }
  return out;
}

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
  if (setAsideIfStalled(g, ex, in, out)) reclassify();
  // The goal flown is kept while it is still a frontier and not reached. One
  // reached that is still a frontier is not cleared by being there (cells in
  // the lidar's vertical blind zone, +-15 deg): it is set aside, or the
  // nearest rule would choose it again at once (straight tube: the vehicle
  // hovered 8 s at such a goal until the stall rule set it aside).
  // Reached: at the goal, or at the end of the path to it (a view point
  // within the clearance of a wall is as near as D*+ lets the vehicle come).
  const bool goal_left = g.has_goal && clusterNear(ex, g.goal_W, config.explorer.cluster_size_m);
  const bool reached = (in.p_W - g.goal_W).norm() <= config.reposition_reached_m ||
                       (in.p_W - path_end_W_).norm() <= config.reposition_reached_m;
  if (goal_left && reached) {
    ex.markInaccessible(g.goal_W);
    g.has_goal = false;
    reclassify();
  } else if (goal_left) {
    planner::Path path;
    if (s.planGoal(in.p_W, g.goal_W, true, path) && !path.waypoints_W.empty()) {
      out.kind = goal_kind_;
      out.goal_W = g.goal_W;
      out.path_W = std::move(path.waypoints_W);
      path_end_W_ = out.path_W.back();
      return;
    }
    out.note = std::string("frontier refused by the planner: ") + s.plannerReason();
    ex.markInaccessible(g.goal_W);
    reclassify();
  }
  g.has_goal = false;

  // Candidates: every classified frontier (D and I), priced by path cost.
  struct Candidate {
    std::size_t index;
    double cost;      // path cost from the vehicle (infinity: not priced)
    double bound_m;   // straight-line distance (order among the unpriced)
  };
  std::vector<Candidate> cands;
  std::vector<planner::CellIndex> targets;
  planner::CostMap& layer = s.sharedCostLayer();
  const double ceiling_m = goalCeiling_m(mapper, config.planner.cost.vehicle_radius_m);
  const auto& classified = ex.classified();
  for (std::size_t i = 0; i < classified.size(); ++i) {
    const auto& cc = classified[i];
    if (cc.cluster.num_cells < config_.min_cluster_cells || cc.cluster.view_point_W.z() > ceiling_m) continue;
    if (in.geofence && in.geofence->enabled &&
        !insideShrunk(*in.geofence, cc.cluster.view_point_W, config.geofence_margin_m)) {
      ex.markInaccessible(cc.cluster.id);
      continue;
    }
    planner::CellIndex t;
    const Eigen::Vector3d& vp = cc.cluster.view_point_W;
    if (!layer.validPoint(vp) || !layer.snap(layer.cellOf(vp), config.planner.snap_radius_m, t)) {
      ex.markInaccessible(cc.cluster.id);  // no traversable cell near it: D*+ would refuse it too
      continue;
    }
    cands.push_back({i, 0.0, (vp - in.p_W).norm()});
    targets.push_back(t);
  }
  if (cands.empty()) {
    out.kind = GoalKind::None;
    out.no_reachable_frontier = true;
    out.note = r.num_clusters == 0 ? "no frontier left" : "no reachable frontier left";
    return;
  }
  bool capped = false;
  const std::vector<double> costs =
      pathCostsFrom(layer, in.p_W, config.planner.snap_radius_m, targets, config_.max_expansions, capped);
  std::vector<Candidate> ranked;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    cands[k].cost = costs[k];
    // Not reached by a search that was not capped: no path exists.
    if (!std::isfinite(costs[k]) && !capped) {
      ex.markInaccessible(classified[cands[k].index].cluster.id);
      continue;
    }
    ranked.push_back(cands[k]);
  }
  if (ranked.empty()) {
    out.kind = GoalKind::None;
    out.note = "no frontier reachable from the vehicle";
    return;
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const Candidate& a, const Candidate& b) {
    return a.cost < b.cost || (a.cost == b.cost && a.bound_m < b.bound_m);
  });
  std::size_t best = ranked.size();
  planner::Path best_path;
  for (std::size_t k = 0; k < ranked.size() && static_cast<int>(k) < config_.max_searches_per_scan; ++k) {
    const auto& cc = classified[ranked[k].index];
    planner::Path path;
    if (s.planGoal(in.p_W, cc.cluster.view_point_W, false, path) && !path.waypoints_W.empty()) {
      best = k;
      best_path = std::move(path);
      break;
    }
    out.note = std::string("frontier refused by the planner: ") + s.plannerReason();
    ex.markInaccessible(cc.cluster.id);
  }
  if (best == ranked.size()) {
    out.kind = GoalKind::None;  // none confirmed this scan; the next scan goes on
    return;
  }
  const explorer::ClassifiedCluster chosen = classified[ranked[best].index];
  goal_kind_ = chosen.direct ? GoalKind::Direct : GoalKind::Reposition;
  out.kind = goal_kind_;
  out.goal_W = chosen.cluster.view_point_W;
  out.path_W = std::move(best_path.waypoints_W);
  path_end_W_ = out.path_W.back();
  out.new_goal = true;
  g.goal_W = out.goal_W;
  g.has_goal = true;
  g.progress.start(in.t_s, (in.p_W - g.goal_W).norm());
}

}  // namespace mcq::autonomy
