#pragma once
// Every conversion between the flight stack's plain C++ types and DDS
// messages, in one place, with the validation of incoming samples: a sample
// that fails is refused with a reason (counted by the caller), never asserted.

#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mcq_lidar.h"
#include "mcq_mission.h"
#include "mcq_sim.h"
#include "mcq_vehicle.h"

#include "autonomy/flight_stack.hpp"
#include "control/inertial_navigator.hpp"
#include "dds/conversions.hpp"
#include "mission/command.hpp"
#include "mission/command_gate.hpp"
#include "mission/plan.hpp"
#include "onboard/lidar_scan.hpp"

namespace mcq::flight {

// The shared conversions (dds/conversions.hpp) used here and in flight_node.cpp.
using dds::finite;
using dds::stampOf;
using dds::toSeconds;
using dds::vec3FromMsg;
using dds::vec3ToMsg;

// State estimate: finite, unit quaternion, plausible magnitudes.
inline std::optional<std::string> toEstimate(const msg::VehicleState& m, autonomy::VehicleEstimate& out) {
  if (!m.valid()) return "estimate flagged invalid";
  if (!finite(m.p_W()) || !finite(m.v_W()) || !finite(m.w_B())) return "non-finite position, velocity or rate";
  const auto& q = m.q_WB();
  const double qn = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-3) return "attitude quaternion not unit";
  const Eigen::Vector3d p = vec3FromMsg(m.p_W()), v = vec3FromMsg(m.v_W()), w = vec3FromMsg(m.w_B());
  if (p.cwiseAbs().maxCoeff() > 1e5) return "position beyond 100 km";
  if (v.norm() > 50.0) return "speed above 50 m/s";
  if (w.norm() > 50.0) return "angular rate above 50 rad/s";
  out.t_s = toSeconds(m.stamp());
  out.p_W = p;
  out.v_W = v;
  out.q_WB = dds::quatFromMsg(q).normalized();
  out.w_B = w;
  return std::nullopt;
}

// IMU sample: finite, unit quaternion, plausible rate and specific force.
inline std::optional<std::string> toImu(const msg::ImuSample& m, control::ImuReading& out) {
  if (!m.valid()) return "IMU sample flagged invalid";
  if (!finite(m.w_B()) || !finite(m.f_B())) return "non-finite rate or specific force";
  const auto& q = m.q_WB();
  const double qn = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-3) return "attitude quaternion not unit";
  const Eigen::Vector3d w = vec3FromMsg(m.w_B()), f = vec3FromMsg(m.f_B());
  if (w.norm() > 50.0) return "angular rate above 50 rad/s";
  // Generous: a touchdown is a shock (the simulated floor stops the legs within one 5 ms step).
  if (f.norm() > 1000.0) return "specific force above 1000 m/s^2";
  out.t_s = toSeconds(m.stamp());
  out.q_WB = dds::quatFromMsg(q).normalized();
  out.w_B = w;
  out.f_B = f;
  return std::nullopt;
}

// A scan into the onboard layer's form (points in the lidar frame; the
// onboard layer places them in the world with the state of the step that
// maps them). `out`'s buffers are reused.
inline void toScanSample(const msg::LidarScan& m, onboard::LidarScanSample& out) {
  out.t_s = toSeconds(m.stamp());
  out.p_B_L = finite(m.p_B_L()) ? vec3FromMsg(m.p_B_L()) : Eigen::Vector3d::Zero();
  out.max_range_m = std::isfinite(m.max_range_m()) && m.max_range_m() > 0 ? m.max_range_m() : 100.f;
  out.points_L.resize(m.points().size());
  for (std::size_t i = 0; i < m.points().size(); ++i) {
    const auto& p = m.points()[i];
    out.points_L[i] = {p.x(), p.y(), p.z(), p.ring()};
  }
}

// Simulator clock: stamp = step x dt with dt in (0, 1] s, as mcq_sim counts
// time; anything else is not a clock the flight stack can follow.
inline std::optional<std::string> checkClock(const msg::SimClock& m) {
  const long long dt = m.dt_ns();
  if (dt <= 0 || dt > 1000000000LL) return "step length " + std::to_string(dt) + " ns not in (0, 1] s";
  if (m.stamp().t_ns() < 0) return "negative time";
  if (m.step() > static_cast<unsigned long long>(std::numeric_limits<long long>::max() / dt))
    return "step number beyond any mission";
  const long long expect = static_cast<long long>(m.step()) * dt;
  if (std::llabs(m.stamp().t_ns() - expect) > dt / 2) return "stamp does not match step x step length";
  return std::nullopt;
}

// A scan's header and points: a whole scan is refused (not mapped, its
// sequence number not taken) when its frame is not finite or when most of
// its points are not finite or out of range.
inline std::optional<std::string> checkScan(const msg::LidarScan& m) {
  if (m.points().size() > 200000) return "more than 200,000 points";
  if (!finite(m.p_B_L())) return "non-finite lidar mount offset";
  if (!std::isfinite(m.max_range_m()) || m.max_range_m() <= 0.f || m.max_range_m() > 1000.f)
    return "max range not finite in (0, 1000] m";
  std::size_t bad = 0;
  const float max_r = m.max_range_m() * 1.05f;
  for (const auto& pt : m.points()) {
    const float r2 = pt.x() * pt.x() + pt.y() * pt.y() + pt.z() * pt.z();
    if (!std::isfinite(r2) || r2 > max_r * max_r) ++bad;
  }
  if (bad * 2 > m.points().size())
    return std::to_string(bad) + " of " + std::to_string(m.points().size()) + " points non-finite or out of range";
  return std::nullopt;
}

inline std::optional<std::string> toBattery(const msg::BatteryState& m, autonomy::BatteryReading& out) {
  if (!std::isfinite(m.soc()) || m.soc() < -0.01 || m.soc() > 1.01) return "state of charge outside 0..1";
  if (!std::isfinite(m.energy_used_J()) || m.energy_used_J() < 0) return "energy used not finite and >= 0";
  if (!std::isfinite(m.capacity_J()) || m.capacity_J() <= 0) return "capacity not finite and > 0";
  if (!std::isfinite(m.power_W()) || m.power_W() < 0 || m.power_W() > 1e5) return "power not finite in 0..100 kW";
  out.t_s = toSeconds(m.stamp());
  out.soc = m.soc();
  out.energy_used_J = m.energy_used_J();
  out.capacity_J = m.capacity_J();
  out.power_W = m.power_W();
  return std::nullopt;
}

inline mission::MissionPlan toPlan(const msg::MissionPlan& m) { return dds::planFromMsg(m); }
inline std::optional<mission::CommandKind> toCommand(msg::CommandKind k) { return dds::commandFromMsg(k); }
// A command as the command gate checks it; nullopt for an unknown kind.
inline std::optional<mission::CommandEnvelope> toCommandEnvelope(const msg::MissionCommand& m) {
  const auto kind = toCommand(m.kind());
  if (!kind) return std::nullopt;
  mission::CommandEnvelope c;
  c.kind = *kind;
  c.issuer = m.issuer();
  c.sequence = m.sequence_number();
  c.expires_t_ns = m.expires_t_ns();
  c.plan_id = m.plan_id();
  c.plan_version = m.plan_version();
  return c;
}

inline void fillStatus(const autonomy::FlightStatus& s, std::uint32_t seq, msg::MissionStatus& m) {
  m.stamp(stampOf(s.t_s));
  m.seq(seq);
  m.phase(dds::phaseToMsg(s.phase));
  m.plan_id(s.plan_id);
  m.plan_version(s.plan_version);
  m.mission_time_s(s.mission_time_s);
  m.time_budget_s(s.time_budget_s);
  m.battery_soc(s.battery.soc);
  m.energy_used_J(s.battery.energy_used_J);
  m.power_W(s.battery.power_W);
  m.energy_to_home_J(s.energy_to_home_J);
  m.explored_volume_m3(s.explored_volume_m3);
  m.distance_from_base_m(s.distance_from_base_m);
  m.goal_valid(s.goal_valid);
  m.goal_W(vec3ToMsg(s.goal_W));
  m.goal_kind(s.goal_valid ? autonomy::toString(s.goal_kind) : "");
  m.p_W(vec3ToMsg(s.estimate.p_W));
  m.v_W(vec3ToMsg(s.estimate.v_W));
  m.yaw_rad(s.yaw_rad);
  m.forward_speed_m_s(s.forward_speed_m_s);
  m.frontiers_direct(static_cast<uint32_t>(s.frontiers_direct));
  m.frontiers_indirect(static_cast<uint32_t>(s.frontiers_indirect));
  m.repositions(static_cast<uint32_t>(s.repositions));
  m.rejected_samples(static_cast<uint32_t>(s.rejected_samples));
  m.near_hover_frac(s.near_hover_frac);
  m.reason(s.reason);
}

}  // namespace mcq::flight
