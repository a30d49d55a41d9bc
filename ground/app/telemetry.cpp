#include "app/telemetry.hpp"

#include <cmath>

namespace mcq::ground::app {

namespace {
bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }
}  // namespace

std::optional<std::string> firstInvalidField(const StatusSample& s) {
  // The order follows the message so the first bad field is named.
  const std::pair<const char*, double> scalars[] = {
      {"stamp", s.t_s},
      {"mission_time_s", s.mission_time_s},
      {"time_budget_s", s.time_budget_s},
      {"battery_soc", s.battery_soc},
      {"energy_used_J", s.energy_used_J},
      {"power_W", s.power_W},
      {"energy_to_home_J", s.energy_to_home_J},
      {"explored_volume_m3", s.explored_volume_m3},
      {"distance_from_base_m", s.distance_from_base_m},
      {"yaw_rad", s.yaw_rad},
      {"forward_speed_m_s", s.forward_speed_m_s},
      {"near_hover_frac", s.near_hover_frac},
  };
  for (const auto& [name, value] : scalars)
    if (!std::isfinite(value)) return std::string(name);
  if (!finite3(s.p_W)) return std::string("p_W");
  if (!finite3(s.v_W)) return std::string("v_W");
  if (s.goal_valid && !finite3(s.goal_W)) return std::string("goal_W");
  if (s.battery_soc < -0.01 || s.battery_soc > 1.01) return std::string("battery_soc");
  return std::nullopt;
}

std::optional<std::string> firstInvalidField(const BatterySample& s) {
  const std::pair<const char*, double> scalars[] = {
      {"stamp", s.t_s},           {"soc", s.soc},         {"energy_used_J", s.energy_used_J},
      {"capacity_J", s.capacity_J}, {"power_W", s.power_W},
  };
  for (const auto& [name, value] : scalars)
    if (!std::isfinite(value)) return std::string(name);
  if (s.soc < -0.01 || s.soc > 1.01) return std::string("soc");
  return std::nullopt;
}

Derivatives::Value Derivatives::update(const StatusSample& s) {
  Value out;
  if (has_prev_ && s.t_s > prev_t_s_) {
    const double dt_s = s.t_s - prev_t_s_;
    out.accel_m_s2 = (s.v_W - prev_v_W_).norm() / dt_s;
    // Wrap the yaw difference to (-pi, pi] so crossing +-pi is not a spike.
    const double dyaw = std::remainder(s.yaw_rad - prev_yaw_rad_, 2.0 * M_PI);
    out.yaw_rate_rad_s = dyaw / dt_s;
  }
  if (!has_prev_ || s.t_s > prev_t_s_) {
    has_prev_ = true;
    prev_t_s_ = s.t_s;
    prev_v_W_ = s.v_W;
    prev_yaw_rad_ = s.yaw_rad;
  }
  return out;
}

bool MissionEndDetector::update(mission::Phase phase) {
  if (ended_) return true;
  if (mission::isAirborne(phase)) saw_airborne_ = true;
  if (phase == mission::Phase::Aborted || (phase == mission::Phase::Landed && saw_airborne_)) {
    ended_ = true;
    end_phase_ = phase;
  }
  return ended_;
}

TelemetrySample toTelemetry(const StatusSample& s, const Derivatives::Value& d) {
  TelemetrySample t;
  t.t_s = s.t_s;
  t.phase = mission::toString(s.phase);
  t.mission_time_s = s.mission_time_s;
  t.x_m = s.p_W.x();
  t.y_m = s.p_W.y();
  t.z_m = s.p_W.z();
  t.vx_m_s = s.v_W.x();
  t.vy_m_s = s.v_W.y();
  t.vz_m_s = s.v_W.z();
  t.yaw_rad = s.yaw_rad;
  t.forward_speed_m_s = s.forward_speed_m_s;
  t.accel_m_s2 = d.accel_m_s2;
  t.yaw_rate_rad_s = d.yaw_rate_rad_s;
  t.battery_soc = s.battery_soc;
  t.energy_used_J = s.energy_used_J;
  t.power_W = s.power_W;
  t.explored_volume_m3 = s.explored_volume_m3;
  t.distance_from_base_m = s.distance_from_base_m;
  const double nan = std::nan("");
  t.goal_x_m = s.goal_valid ? s.goal_W.x() : nan;
  t.goal_y_m = s.goal_valid ? s.goal_W.y() : nan;
  t.goal_z_m = s.goal_valid ? s.goal_W.z() : nan;
  t.frontiers_direct = s.frontiers_direct;
  t.frontiers_indirect = s.frontiers_indirect;
  t.repositions = s.repositions;
  t.rejected_samples = s.rejected_samples;
  return t;
}

EventRecord toRecord(const EventSample& e) { return {e.t_s, e.source, e.severity, e.code, e.text}; }

StatusView toView(const StatusSample& s, double since_last_s, bool link_lost) {
  StatusView v;
  v.phase = mission::toString(s.phase);
  v.mission_time_s = s.mission_time_s;
  v.time_budget_s = s.time_budget_s;
  v.battery_soc = s.battery_soc;
  v.explored_volume_m3 = s.explored_volume_m3;
  v.distance_from_base_m = s.distance_from_base_m;
  v.goal_valid = s.goal_valid;
  v.goal_W = s.goal_W;
  v.goal_kind = s.goal_kind;
  v.link_lost = link_lost;
  v.since_last_telemetry_s = since_last_s;
  return v;
}

}  // namespace mcq::ground::app
