#pragma once
// The whole control chain for the process layer: speed-limited reference -> NMPC
// (20 Hz, by t_s) -> yaw reference + attitude loop + mixer (every call, 200 Hz).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "control/attitude_controller.hpp"
#include "control/errors.hpp"
#include "control/mixer.hpp"
#include "control/nmpc.hpp"
#include "control/vehicle_config.hpp"
#include "control/yaw_reference.hpp"

namespace mcq::control {

struct FlightControllerConfig {
  VehicleConfig vehicle;           // copied into the attitude loop, mixer and NMPC gravity
  NmpcConfig nmpc;
  AttitudeControllerConfig attitude;  // its .vehicle is overwritten by `vehicle`
  YawReferenceConfig yaw;
  double nmpc_period_s = 0.05;     // NMPC runs when t_s has advanced this much (20 Hz)
  double max_speed_m_s = 1.0;      // mission-plan speed limit applied to the reference
  // A static target (v_ref = 0), or any target farther than max_speed * lookahead, is
  // reached along a straight speed profile: accelerate at max_accel up to max_speed,
  // brake at max_accel to stop on it (the NMPC gets this profile per prediction step).
  double max_accel_m_s2 = 0.6;     // Mars: g tan(0.3 rad) = 1.15 m/s^2 at full tilt
  double carrot_lookahead_s = 2.0;
  // Offset-free tracking: the NMPC has no integral action, so a slow integrator of the
  // position error (only near hover at a static reference) shifts the target it is given.
  double position_integral_gain_1_s = 0.3;  // offset' = gain * (p_ref - p); 0 disables
  double integral_zone_m = 0.5;
  double integral_max_speed_m_s = 0.2;  // integrate only when slower than this
  double integral_limit_m = 0.5;            // per axis
};

class FlightController {
 public:
  struct Input {
    double t_s = 0.0;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
    Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
    Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_ref_W = Eigen::Vector3d::Zero();  // may be zero
    double yaw_ref_rad = 0.0;
  };

  explicit FlightController(FlightControllerConfig config = {});
  void reset();
  // Eight rotor speeds (rad/s), rotor i at index i-1 (paper Eq. 1 numbering).
  // Throws ControlInputError naming the field if an input is not finite (or t_s goes
  // backwards); the previous command should then be kept by the caller.
  std::array<double, 8> update(const Input& in);

  // Mission-plan speed limit; throws ControlConfigError unless > 0 and finite.
  void setMaxSpeed(double max_speed_m_s);
  const NmpcResult& lastNmpcResult() const { return last_result_; }
  const Eigen::Vector3d& integralOffset() const { return integral_offset_W_; }
  const NmpcStatistics& nmpcStatistics() const { return nmpc_.statistics(); }
  const AttitudeSetpoint& attitudeSetpoint() const { return setpoint_; }
  const Wrench& lastWrench() const { return wrench_; }
  const MixerOutput& lastMixerOutput() const { return mix_; }
  const Nmpc& nmpc() const { return nmpc_; }
  const FlightControllerConfig& config() const { return config_; }

 private:
  void runNmpc(const Input& in);

  FlightControllerConfig config_;
  Nmpc nmpc_;
  AttitudeController attitude_;
  Mixer mixer_;
  YawReference yaw_;
  NmpcResult last_result_;
  AttitudeSetpoint setpoint_;
  Wrench wrench_;
  MixerOutput mix_;
  NmpcInput u_applied_;
  Eigen::Vector3d integral_offset_W_ = Eigen::Vector3d::Zero();
  std::vector<NmpcState> refs_;  // per-step NMPC reference (preallocated)
  double t_last_s_ = 0.0, t_next_nmpc_s_ = 0.0;
  bool started_ = false;
};

FlightControllerConfig makeFlightControllerConfig(const VehicleConfig& vehicle);

}  // namespace mcq::control
