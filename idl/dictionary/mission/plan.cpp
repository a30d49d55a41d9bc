#include "mission/plan.hpp"

namespace mcq::mission {

namespace {
bool sameParams(const ExplorationParams& a, const ExplorationParams& b) {
  return a.n_neighbours == b.n_neighbours && a.known_radius_m == b.known_radius_m &&
         a.fov_h_rad == b.fov_h_rad && a.height_band_m == b.height_band_m &&
         a.w_angle == b.w_angle && a.w_height == b.w_height && a.w_distance == b.w_distance &&
         a.stop_and_plan == b.stop_and_plan && a.stop_planning_s == b.stop_planning_s &&
         a.stop_segment_m == b.stop_segment_m && a.strategy == b.strategy;
}
bool sameTrajectory(const std::vector<TrajectoryPoint>& a, const std::vector<TrajectoryPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].t_s != b[i].t_s || a[i].p_H != b[i].p_H || a[i].has_yaw != b[i].has_yaw ||
        (a[i].has_yaw && a[i].yaw_rad != b[i].yaw_rad))
      return false;
  return true;
}
}  // namespace

bool knownStrategy(const std::string& name) {
  return name == kStrategyIncremental || name == kStrategyNearest || name == kStrategyGraph;
}

bool samePlanContent(const MissionPlan& a, const MissionPlan& b) {
  return a.plan_id == b.plan_id && a.version == b.version && a.time_budget_s == b.time_budget_s &&
         a.max_speed_m_s == b.max_speed_m_s && a.takeoff_height_m == b.takeoff_height_m &&
         sameParams(a.exploration, b.exploration) &&
         a.battery_reserve_frac == b.battery_reserve_frac && a.home_at_start == b.home_at_start &&
         a.home_W == b.home_W && a.geofence.enabled == b.geofence.enabled &&
         a.geofence.min_W == b.geofence.min_W && a.geofence.max_W == b.geofence.max_W &&
         a.world == b.world && a.vehicle == b.vehicle && sameTrajectory(a.trajectory, b.trajectory);
}

}  // namespace mcq::mission
