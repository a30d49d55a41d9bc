#include "autonomy/incremental_frontier_strategy.hpp"

#include "autonomy/exploration_pipeline.hpp"

namespace mcq::autonomy {

bool clusterNear(const explorer::Explorer& e, const Eigen::Vector3d& p_W, double radius_m) {
  for (const auto& c : e.classified())
    if ((c.cluster.view_point_W - p_W).norm() < radius_m) return true;
  return false;
}

double goalCeiling_m(const mapping::Mapper& mapper, double clearance_m) {
  double x = 0.0, y = 0.0, z = 0.0;
  mapper.tree().getMetricMax(x, y, z);
  return z - clearance_m;
}

bool insideShrunk(const mission::Geofence& g, const Eigen::Vector3d& p_W, double margin_m) {
  return (p_W.array() >= g.min_W.array() + margin_m).all() && (p_W.array() <= g.max_W.array() - margin_m).all();
}

void IncrementalFrontierStrategy::explore(GoalServices& s, const ExplorationInput& in, explorer::ExplorationResult& r,
                                          ExplorationOutput& out) {
  const ExplorationPipelineConfig& config = s.config();
  explorer::Explorer& ex = s.explorer();
  const mapping::Mapper& mapper = s.mapper();
  GoalState& g = s.goal();
  // A dead end is an empty D after Alg. 2 (Sec. 6). A single scan's D can be
  // empty for reasons that pass within a scan or two (the direction of travel
  // swinging while the vehicle turns, the frontier it flies to just seen,
  // cells of the lidar's vertical blind zone close by): measured in the
  // straight tube, the phase flipped explore <-> reposition every 0.1-0.5 s.
  // So a dead end is confirmed only when D stays empty for
  // dead_end_confirm_s; until then the vehicle keeps its direct goal while
  // that goal is still a frontier and not reached.
  // The sky is not the cave: a skylight shaft's open top returns no lidar hit,
  // so the cells above it stay unknown and its frontiers never close, and
  // nothing of the map can ever be known above the shaft's rim. So no goal
  // above the top of the known map less the planner's clearance (the
  // baselines' ceiling, goalCeiling_m): in a tube a view point keeps that
  // clearance from the rock above it anyway, so the rule binds only where
  // the map has no top, at the rim, in every world, without a fence. The
  // top only rises: the explorer classifies with the last scan's ceiling
  // and again only if its choice is above this one.
  const double ceiling_m = s.knownTop_m() - config.planner.cost.vehicle_radius_m;
  ex.setGoalCeiling(ceiling_m);
  if (r.kind != explorer::GoalKind::None && r.goal_W.z() > ceiling_m) {
    ex.classifyAndSelect(mapper, in.p_W, in.v_fwd_W, r);
    out.frontiers_direct = r.num_direct;
    out.frontiers_indirect = r.num_indirect;
  }
  if (r.kind == explorer::GoalKind::Direct) g.last_direct_t_s = in.t_s;
  // The goal flown has not come closer for a while (goal_progress.hpp): set
  // its frontier aside and choose again, as for a goal the planner refuses.
  if (setAsideIfStalled(g, ex, in, out)) {
    ex.classifyAndSelect(mapper, in.p_W, in.v_fwd_W, r);
    out.frontiers_direct = r.num_direct;
    out.frontiers_indirect = r.num_indirect;
    if (r.kind == explorer::GoalKind::Direct) g.last_direct_t_s = in.t_s;
  }
  const explorer::ExplorationResult selected = r;
  bool kept_direct = false;
  if (r.kind == explorer::GoalKind::Reposition && g.kind == GoalKind::Direct && g.has_goal &&
      in.t_s - g.last_direct_t_s < config.dead_end_confirm_s &&
      (in.p_W - g.goal_W).norm() > config.reposition_reached_m &&
      clusterNear(ex, g.goal_W, config.explorer.cluster_size_m)) {
    r.kind = explorer::GoalKind::Direct;
    r.goal_W = g.goal_W;
    kept_direct = true;
  }
  // A global re-position relocates the vehicle to a previously partially
  // seen part of the tube (Sec. 6): it is a commitment, flown while its
  // frontier is still one and not reached, even when a directly accessible
  // frontier appears on the way. Otherwise the choice by Eq. 3 flips between
  // clusters as the vehicle moves, and a frontier of D on the way back
  // (leftovers of the lidar's blind zone along a tube already flown) ends the
  // re-position: measured in the demo, the re-position from the east dead
  // end to the unexplored north-east branch was given up after 12 s for
  // leftovers 30-90 m back down the main tube, followed for 230 s past three
  // unexplored branches (docs/explorer.md, section 8).
  bool kept_reposition = false;
  if (r.kind != explorer::GoalKind::None && g.kind == GoalKind::Reposition && g.has_goal &&
      (in.p_W - g.goal_W).norm() > config.reposition_reached_m &&
      clusterNear(ex, g.goal_W, config.explorer.cluster_size_m)) {
    kept_reposition = r.kind != explorer::GoalKind::Reposition || (r.goal_W - g.goal_W).norm() > 0.0;
    r.kind = explorer::GoalKind::Reposition;
    r.goal_W = g.goal_W;
  }
  // A goal the planner cannot reach, or outside the plan's geofence, is
  // marked inaccessible and the next best one is tried, a few times per scan
  // at most (bounded work).
  for (int attempt = 0; attempt < 4; ++attempt) {
    if (r.kind == explorer::GoalKind::None) {
      out.kind = GoalKind::None;
      out.no_reachable_frontier = true;
      out.note = r.num_clusters == 0 ? "no frontier left" : "no reachable frontier left";
      g.has_goal = false;
      return;
    }
    if (in.geofence && in.geofence->enabled && !insideShrunk(*in.geofence, r.goal_W, config.geofence_margin_m)) {
      ex.markInaccessible(r.cluster_id);
      ex.classifyAndSelect(mapper, in.p_W, in.v_fwd_W, r);
      out.frontiers_direct = r.num_direct;
      out.frontiers_indirect = r.num_indirect;
      continue;
    }
    const bool same_goal = g.has_goal && (r.goal_W - g.goal_W).norm() < config.goal_change_m;
    planner::Path path;
    if (s.planGoal(in.p_W, r.goal_W, same_goal, path) && !path.waypoints_W.empty()) {
      out.kind = r.kind == explorer::GoalKind::Direct ? GoalKind::Direct : GoalKind::Reposition;
      out.goal_W = r.goal_W;
      out.path_W = std::move(path.waypoints_W);
      out.new_goal = !same_goal;
      if (!same_goal) {
        g.goal_W = r.goal_W;
        g.progress.start(in.t_s, (in.p_W - g.goal_W).norm());
      }
      g.has_goal = true;
      return;
    }
    if (kept_direct || kept_reposition) {
      // The kept goal is no longer reachable: take Alg. 2's choice after all
      // (the kept goal's cluster is not the one r names, so nothing is marked).
      r = selected;
      kept_direct = kept_reposition = false;
      g.has_goal = false;
      continue;
    }
    out.note = std::string("frontier refused by the planner: ") + s.plannerReason();
    ex.markInaccessible(r.cluster_id);
    g.has_goal = false;
    ex.classifyAndSelect(mapper, in.p_W, in.v_fwd_W, r);
    out.frontiers_direct = r.num_direct;
    out.frontiers_indirect = r.num_indirect;
  }
  out.kind = GoalKind::None;  // tried enough for this scan; the next scan goes on
}

}  // namespace mcq::autonomy
