#pragma once
// Every conversion between the ground station's plain C++ types and the DDS
// messages (idl/mcq_mission.idl, mcq_common.idl, mcq_sim.idl), in one place.
#include <cstdint>
#include <string>

#include "mcq_common.h"
#include "mcq_mission.h"
#include "mcq_sim.h"

#include "dds/plan_convert.hpp"
#include "app/map_assembler.hpp"
#include "app/telemetry.hpp"
#include "mission/command.hpp"
#include "mission/plan.hpp"

namespace mcq::ground::app {

inline msg::Vec3 toMsg(const Eigen::Vector3d& v) { return dds::vec3ToMsg(v); }

inline Eigen::Vector3d fromMsg(const msg::Vec3& m) { return dds::vec3FromMsg(m); }

inline msg::Stamp stampNs(std::int64_t t_ns) {
  msg::Stamp s;
  s.t_ns(t_ns);
  return s;
}

inline double seconds(const msg::Stamp& s) { return static_cast<double>(s.t_ns()) * 1e-9; }

// The enums are declared in the same order in the IDL and in mission/command.hpp.
inline msg::CommandKind toMsg(mission::CommandKind k) { return static_cast<msg::CommandKind>(k); }
inline mission::CommandKind fromMsg(msg::CommandKind k) { return static_cast<mission::CommandKind>(k); }

// A phase number the ground does not know (newer flight software) maps to
// Failsafe rather than to undefined behaviour.
inline mission::Phase phaseFromMsg(msg::Phase p) {
  const auto v = static_cast<int>(p);
  if (v < 0 || v > static_cast<int>(mission::Phase::Failsafe)) return mission::Phase::Failsafe;
  return static_cast<mission::Phase>(v);
}

inline const char* severityName(msg::Severity s) {
  switch (s) {
    case msg::SEVERITY_INFO: return "info";
    case msg::SEVERITY_WARNING: return "warning";
    case msg::SEVERITY_ERROR: return "error";
    case msg::SEVERITY_CRITICAL: return "critical";
  }
  return "unknown";
}

inline msg::MissionPlan toMsg(const mission::MissionPlan& p, std::int64_t stamp_ns) {
  return dds::planToMsg(p, stamp_ns);
}

inline mission::MissionPlan fromMsg(const msg::MissionPlan& m) { return dds::planFromMsg(m); }

inline StatusSample fromMsg(const msg::MissionStatus& m) {
  StatusSample s;
  s.t_s = seconds(m.stamp());
  s.seq = m.seq();
  s.phase = phaseFromMsg(m.phase());
  s.plan_id = m.plan_id();
  s.plan_version = m.plan_version();
  s.mission_time_s = m.mission_time_s();
  s.time_budget_s = m.time_budget_s();
  s.battery_soc = m.battery_soc();
  s.energy_used_J = m.energy_used_J();
  s.power_W = m.power_W();
  s.energy_to_home_J = m.energy_to_home_J();
  s.explored_volume_m3 = m.explored_volume_m3();
  s.distance_from_base_m = m.distance_from_base_m();
  s.goal_valid = m.goal_valid();
  s.goal_W = fromMsg(m.goal_W());
  s.goal_kind = m.goal_kind();
  s.p_W = fromMsg(m.p_W());
  s.v_W = fromMsg(m.v_W());
  s.yaw_rad = m.yaw_rad();
  s.forward_speed_m_s = m.forward_speed_m_s();
  s.frontiers_direct = m.frontiers_direct();
  s.frontiers_indirect = m.frontiers_indirect();
  s.repositions = m.repositions();
  s.rejected_samples = m.rejected_samples();
  s.near_hover_frac = m.near_hover_frac();
  s.reason = m.reason();
  return s;
}

// For the fake flight stack of the tests (and any future ground-side relay).
inline msg::MissionStatus toMsg(const StatusSample& s) {
  msg::MissionStatus m;
  m.stamp(stampNs(static_cast<std::int64_t>(s.t_s * 1e9)));
  m.seq(s.seq);
  m.phase(static_cast<msg::Phase>(s.phase));
  m.plan_id(s.plan_id);
  m.plan_version(s.plan_version);
  m.mission_time_s(s.mission_time_s);
  m.time_budget_s(s.time_budget_s);
  m.battery_soc(s.battery_soc);
  m.energy_used_J(s.energy_used_J);
  m.power_W(s.power_W);
  m.energy_to_home_J(s.energy_to_home_J);
  m.explored_volume_m3(s.explored_volume_m3);
  m.distance_from_base_m(s.distance_from_base_m);
  m.goal_valid(s.goal_valid);
  m.goal_W(toMsg(s.goal_W));
  m.goal_kind(s.goal_kind);
  m.p_W(toMsg(s.p_W));
  m.v_W(toMsg(s.v_W));
  m.yaw_rad(s.yaw_rad);
  m.forward_speed_m_s(s.forward_speed_m_s);
  m.frontiers_direct(s.frontiers_direct);
  m.frontiers_indirect(s.frontiers_indirect);
  m.repositions(s.repositions);
  m.rejected_samples(s.rejected_samples);
  m.near_hover_frac(s.near_hover_frac);
  m.reason(s.reason);
  return m;
}

inline EventSample fromMsg(const msg::Event& m) {
  EventSample e;
  e.t_s = seconds(m.stamp());
  e.seq = m.seq();
  e.source = m.source();
  e.severity = severityName(m.severity());
  e.code = m.code();
  e.text = m.text();
  return e;
}

inline BatterySample fromMsg(const msg::BatteryState& m) {
  BatterySample b;
  b.t_s = seconds(m.stamp());
  b.soc = m.soc();
  b.energy_used_J = m.energy_used_J();
  b.capacity_J = m.capacity_J();
  b.power_W = m.power_W();
  return b;
}

// A view over the message's bytes (no copy); valid while `m` lives.
inline MapChunkView viewOf(const msg::MapChunk& m) {
  MapChunkView v;
  v.request_id = m.request_id();
  v.issuer = m.issuer();
  v.index = m.index();
  v.count = m.count();
  v.resolution_m = m.resolution_m();
  v.data = &m.data();
  return v;
}

}  // namespace mcq::ground::app
