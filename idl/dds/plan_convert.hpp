#pragma once
// The mission plan between its plain model (flight/mission, shared by the
// flight stack and the ground station) and its DDS message, in one place for
// both ends.

#include <cstdint>

#include "dds/vec_convert.hpp"
#include "mcq_mission.h"
#include "mission/plan.hpp"

namespace mcq::dds {

inline msg::MissionPlan planToMsg(const mission::MissionPlan& p, std::int64_t stamp_ns) {
  msg::MissionPlan m;
  m.plan_id(p.plan_id);
  m.version(p.version);
  msg::Stamp stamp;
  stamp.t_ns(stamp_ns);
  m.stamp(stamp);
  m.time_budget_s(p.time_budget_s);
  m.max_speed_m_s(p.max_speed_m_s);
  m.takeoff_height_m(p.takeoff_height_m);
  msg::ExplorationParams e;
  e.n_neighbours(p.exploration.n_neighbours);
  e.known_radius_m(p.exploration.known_radius_m);
  e.fov_h_rad(p.exploration.fov_h_rad);
  e.height_band_m(p.exploration.height_band_m);
  e.w_angle(p.exploration.w_angle);
  e.w_height(p.exploration.w_height);
  e.w_distance(p.exploration.w_distance);
  e.stop_and_plan(p.exploration.stop_and_plan);
  e.stop_planning_s(p.exploration.stop_planning_s);
  e.stop_segment_m(p.exploration.stop_segment_m);
  e.strategy(p.exploration.strategy);
  m.exploration(e);
  m.battery_reserve_frac(p.battery_reserve_frac);
  m.home_at_start(p.home_at_start);
  m.home_W(vec3ToMsg(p.home_W));
  msg::Geofence g;
  g.enabled(p.geofence.enabled);
  g.min_W(vec3ToMsg(p.geofence.min_W));
  g.max_W(vec3ToMsg(p.geofence.max_W));
  m.geofence(g);
  m.world(p.world);
  m.vehicle(p.vehicle);
  m.trajectory().reserve(p.trajectory.size());
  for (const auto& q : p.trajectory) {
    msg::TrajectoryPoint t;
    t.t_s(q.t_s);
    t.p_H(vec3ToMsg(q.p_H));
    t.has_yaw(q.has_yaw);
    t.yaw_rad(q.yaw_rad);
    m.trajectory().push_back(t);
  }
  return m;
}

// No validation here: the receiver runs mission::validatePlan on the result.
inline mission::MissionPlan planFromMsg(const msg::MissionPlan& m) {
  mission::MissionPlan p;
  p.plan_id = m.plan_id();
  p.version = m.version();
  p.time_budget_s = m.time_budget_s();
  p.max_speed_m_s = m.max_speed_m_s();
  p.takeoff_height_m = m.takeoff_height_m();
  p.exploration.n_neighbours = m.exploration().n_neighbours();
  p.exploration.known_radius_m = m.exploration().known_radius_m();
  p.exploration.fov_h_rad = m.exploration().fov_h_rad();
  p.exploration.height_band_m = m.exploration().height_band_m();
  p.exploration.w_angle = m.exploration().w_angle();
  p.exploration.w_height = m.exploration().w_height();
  p.exploration.w_distance = m.exploration().w_distance();
  p.exploration.stop_and_plan = m.exploration().stop_and_plan();
  p.exploration.stop_planning_s = m.exploration().stop_planning_s();
  p.exploration.stop_segment_m = m.exploration().stop_segment_m();
  p.exploration.strategy = m.exploration().strategy();
  p.battery_reserve_frac = m.battery_reserve_frac();
  p.home_at_start = m.home_at_start();
  p.home_W = vec3FromMsg(m.home_W());
  p.geofence.enabled = m.geofence().enabled();
  p.geofence.min_W = vec3FromMsg(m.geofence().min_W());
  p.geofence.max_W = vec3FromMsg(m.geofence().max_W());
  p.world = m.world();
  p.vehicle = m.vehicle();
  p.trajectory.reserve(m.trajectory().size());
  for (const auto& t : m.trajectory()) p.trajectory.push_back({t.t_s(), vec3FromMsg(t.p_H()), t.has_yaw(), t.yaw_rad()});
  return p;
}

}  // namespace mcq::dds
