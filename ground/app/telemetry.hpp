#pragma once
// Plain (DDS-free) views of what the ground receives, their validation, and
// the derived quantities the recorder adds to each telemetry row. The DDS
// messages are turned into these in app/convert.hpp, and only there.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mission/command.hpp"
#include "report/run_files.hpp"
#include "report/status_line.hpp"

namespace mcq::ground::app {

// MissionStatus (idl/mcq_mission.idl), field for field.
struct StatusSample {
  double t_s = 0.0;                 // stamp, s (mission clock)
  std::uint32_t seq = 0;
  mission::Phase phase = mission::Phase::Idle;
  std::string plan_id;
  std::uint32_t plan_version = 0;
  double mission_time_s = 0.0;
  double time_budget_s = 0.0;
  double battery_soc = 0.0;         // 0..1
  double energy_used_J = 0.0;
  double power_W = 0.0;
  double energy_to_home_J = 0.0;
  double explored_volume_m3 = 0.0;
  double distance_from_base_m = 0.0;
  bool goal_valid = false;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  std::string goal_kind;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double forward_speed_m_s = 0.0;
  std::uint32_t frontiers_direct = 0;
  std::uint32_t frontiers_indirect = 0;
  std::uint32_t repositions = 0;
  std::uint32_t rejected_samples = 0;
  double near_hover_frac = 0.0;
  std::string reason;
};

// Event (idl/mcq_common.idl).
struct EventSample {
  double t_s = 0.0;
  std::uint32_t seq = 0;
  std::string source;    // "sim", "flight", "ground"
  std::string severity;  // "info", "warning", "error", "critical"
  std::string code;
  std::string text;
};

// BatteryState (idl/mcq_sim.idl), without the per-rotor powers.
struct BatterySample {
  double t_s = 0.0;
  double soc = 0.0;
  double energy_used_J = 0.0;
  double capacity_J = 0.0;
  double power_W = 0.0;
};

// The name of the first field that is not a finite number (or out of its
// physical range: soc outside [-0.01, 1.01]), or nullopt if the sample is usable.
std::optional<std::string> firstInvalidField(const StatusSample& s);
std::optional<std::string> firstInvalidField(const BatterySample& s);

// Acceleration magnitude and yaw rate from consecutive status samples
// (finite differences of v_W and yaw; the status carries neither).
class Derivatives {
 public:
  struct Value {
    double accel_m_s2 = 0.0;
    double yaw_rate_rad_s = 0.0;
  };
  // First sample, or a stamp that did not advance: zeros.
  Value update(const StatusSample& s);

 private:
  bool has_prev_ = false;
  double prev_t_s_ = 0.0;
  Eigen::Vector3d prev_v_W_ = Eigen::Vector3d::Zero();
  double prev_yaw_rad_ = 0.0;
};

// Decides when `record --until-end` is done: phase LANDED after having been
// airborne, or ABORTED.
class MissionEndDetector {
 public:
  // True once the mission has ended (stays true).
  bool update(mission::Phase phase);
  bool ended() const { return ended_; }
  bool sawAirborne() const { return saw_airborne_; }
  mission::Phase endPhase() const { return end_phase_; }

 private:
  bool saw_airborne_ = false;
  bool ended_ = false;
  mission::Phase end_phase_ = mission::Phase::Idle;
};

// The telemetry.csv row of a status sample (report/run_files.hpp columns);
// the goal is NaN when the flight has none.
TelemetrySample toTelemetry(const StatusSample& s, const Derivatives::Value& d);
EventRecord toRecord(const EventSample& e);
// What `watch` shows; since_last_s and link_lost come from the caller.
StatusView toView(const StatusSample& s, double since_last_s, bool link_lost);

}  // namespace mcq::ground::app
