#pragma once
// Inner attitude loop: tracks the NMPC's (T, phi_ref, theta_ref) and the yaw setpoint
// with a quaternion PD(+I) law on rigid-body dynamics, using the vehicle inertia.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "control/vehicle_config.hpp"

namespace mcq::control {

struct AttitudeControllerConfig {
  VehicleConfig vehicle;
  // Angular-acceleration gains per body axis (torque = J * (...)).
  Eigen::Vector3d kp_1_s2 = Eigen::Vector3d(60.0, 60.0, 4.0);
  Eigen::Vector3d kd_1_s = Eigen::Vector3d(12.0, 12.0, 3.0);  // ~4 % overshoot with the 0.05 s motors
  Eigen::Vector3d ki_1_s3 = Eigen::Vector3d(0.0, 0.0, 0.0);
  double integral_limit_rad_s = 0.2;  // anti-windup bound on the integrated error
  double max_tilt_rad = 0.5;          // safety clamp on the commanded roll/pitch
};

struct AttitudeSetpoint {
  double thrust_m_s2 = 0.0;     // mass-less collective thrust along body z (NMPC u_0)
  double roll_rad = 0.0;        // phi_ref (ZYX Euler, yaw-compensated frame)
  double pitch_rad = 0.0;       // theta_ref
  double yaw_rad = 0.0;         // from YawReference
  double yaw_rate_rad_s = 0.0;  // feed-forward
};

struct Wrench {
  double thrust_N = 0.0;
  Eigen::Vector3d torque_Nm_B = Eigen::Vector3d::Zero();
};

class AttitudeController {
 public:
  explicit AttitudeController(AttitudeControllerConfig config = {});
  void reset();
  Wrench update(const AttitudeSetpoint& sp, const Eigen::Quaterniond& q_WB,
                const Eigen::Vector3d& w_B, double dt_s);
  const AttitudeControllerConfig& config() const { return config_; }

 private:
  AttitudeControllerConfig config_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
};

// q_WB = R_z(yaw) R_y(pitch) R_x(roll) (the NMPC's R(phi, theta) with yaw on the left).
Eigen::Quaterniond quaternionFromEuler(double roll_rad, double pitch_rad, double yaw_rad);
// ZYX Euler angles [roll, pitch, yaw] of q_WB.
Eigen::Vector3d eulerFromQuaternion(const Eigen::Quaterniond& q_WB);

}  // namespace mcq::control
