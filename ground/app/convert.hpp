#pragma once
// Every conversion between the ground station's plain C++ types and the DDS
// messages (idl/mcq_mission.idl, mcq_common.idl, mcq_sim.idl), in one place.
#include <cstdint>
#include <string>

#include "mcq_common.h"
#include "mcq_mission.h"
#include "mcq_sim.h"

#include "dds/conversions.hpp"
#include "app/map_assembler.hpp"
#include "app/telemetry.hpp"
#include "mission/command.hpp"
#include "mission/plan.hpp"

namespace mcq::ground::app {

// The shared conversions (dds/conversions.hpp): vectors, stamps, commands,
// phases and the plan.
using dds::phaseFromMsg;
using dds::stampNs;
using dds::toSeconds;
using dds::vec3FromMsg;
using dds::vec3ToMsg;

inline const char* severityName(msg::Severity s) {
  switch (s) {
    case msg::SEVERITY_INFO: return "info";
    case msg::SEVERITY_WARNING: return "warning";
    case msg::SEVERITY_ERROR: return "error";
    case msg::SEVERITY_CRITICAL: return "critical";
  }
  return "unknown";
}

inline StatusSample fromMsg(const msg::MissionStatus& m) {
  StatusSample s;
  s.t_s = toSeconds(m.stamp());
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
  s.goal_W = vec3FromMsg(m.goal_W());
  s.goal_kind = m.goal_kind();
  s.p_W = vec3FromMsg(m.p_W());
  s.v_W = vec3FromMsg(m.v_W());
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
  m.phase(dds::phaseToMsg(s.phase));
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
  m.goal_W(vec3ToMsg(s.goal_W));
  m.goal_kind(s.goal_kind);
  m.p_W(vec3ToMsg(s.p_W));
  m.v_W(vec3ToMsg(s.v_W));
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
  e.t_s = toSeconds(m.stamp());
  e.seq = m.seq();
  e.source = m.source();
  e.severity = severityName(m.severity());
  e.code = m.code();
  e.text = m.text();
  return e;
}

inline BatterySample fromMsg(const msg::BatteryState& m) {
  BatterySample b;
  b.t_s = toSeconds(m.stamp());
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
