#pragma once
// Every conversion between the DDS messages (idl/*.idl) and the plain types
// they carry that more than one process needs, in one place (voxblox's
// conversions.h): vectors, quaternions and stamps, the mission plan
// (the dictionary's model, idl/dictionary), commands and phases. A process's
// own conversions (its samples' validation, its telemetry) are in its
// app/convert.hpp, built on these.

#include <cmath>
#include <cstdint>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mcq_common.h"
#include "mcq_mission.h"
#include "mission/command.hpp"
#include "mission/plan.hpp"

namespace mcq::dds {

inline msg::Vec3 vec3ToMsg(const Eigen::Vector3d& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
inline Eigen::Vector3d vec3FromMsg(const msg::Vec3& m) { return {m.x(), m.y(), m.z()}; }
inline bool finite(const msg::Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

inline msg::Quat quatToMsg(const Eigen::Quaterniond& q) {
  msg::Quat m;
  m.w(q.w());
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  return m;
}
// As sent: not normalised (the receiver checks the norm first).
inline Eigen::Quaterniond quatFromMsg(const msg::Quat& m) { return {m.w(), m.x(), m.y(), m.z()}; }

// Stamps: nanoseconds of the mission clock.
inline msg::Stamp stampNs(std::int64_t t_ns) {
  msg::Stamp s;
  s.t_ns(t_ns);
  return s;
}
// Seconds to the nearest nanosecond.
inline msg::Stamp stampOf(double t_s) { return stampNs(static_cast<std::int64_t>(std::llround(t_s * 1e9))); }
inline double toSeconds(const msg::Stamp& s) { return static_cast<double>(s.t_ns()) * 1e-9; }

// The enums are declared in the same order in the IDL and in mission/command.hpp.
inline msg::CommandKind commandToMsg(mission::CommandKind k) { return static_cast<msg::CommandKind>(k); }
// Empty for a value the dictionary does not know.
inline std::optional<mission::CommandKind> commandFromMsg(msg::CommandKind k) {
  const int v = static_cast<int>(k);
  if (v < 0 || v > static_cast<int>(mission::CommandKind::Abort)) return std::nullopt;
  return static_cast<mission::CommandKind>(v);
}
inline msg::Phase phaseToMsg(mission::Phase p) { return static_cast<msg::Phase>(static_cast<int>(p)); }
// A phase number the receiver does not know (newer flight software) maps to
// Failsafe rather than to undefined behaviour.
inline mission::Phase phaseFromMsg(msg::Phase p) {
  const auto v = static_cast<int>(p);
  if (v < 0 || v > static_cast<int>(mission::Phase::Failsafe)) return mission::Phase::Failsafe;
  return static_cast<mission::Phase>(v);
}

// The mission plan, for both ends.
inline msg::MissionPlan planToMsg(const mission::MissionPlan& p, std::int64_t stamp_ns) {
  msg::MissionPlan m;
  m.plan_id(p.plan_id);
  m.version(p.version);
  m.stamp(stampNs(stamp_ns));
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
