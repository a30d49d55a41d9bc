#include "control/attitude_controller.hpp"

#include <algorithm>
#include <cmath>

namespace mcq::control {

Eigen::Quaterniond quaternionFromEuler(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d eulerFromQuaternion(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

AttitudeController::AttitudeController(AttitudeControllerConfig config) : config_(config) {}

void AttitudeController::reset() { integral_.setZero(); }

Wrench AttitudeController::update(const AttitudeSetpoint& sp, const Eigen::Quaterniond& q_WB,
                                  const Eigen::Vector3d& w_B, double dt_s) {
  const double tilt = config_.max_tilt_rad;
  const Eigen::Quaterniond q_des = quaternionFromEuler(
      std::clamp(sp.roll_rad, -tilt, tilt), std::clamp(sp.pitch_rad, -tilt, tilt), sp.yaw_rad);
  // Attitude error in body axes: q_e = q_des^-1 q, e = 2 sign(w) vec(q_e) (~ small angles).
  const Eigen::Quaterniond q_e = q_des.conjugate() * q_WB.normalized();
  Eigen::Vector3d e = 2.0 * q_e.vec();
  if (q_e.w() < 0.0) e = -e;  // shortest rotation
  // Desired body rate: the yaw-rate feed-forward expressed in body axes.
  const Eigen::Vector3d w_des_B =
      q_WB.normalized().conjugate() * Eigen::Vector3d(0.0, 0.0, sp.yaw_rate_rad_s);
  if (dt_s > 0.0) {
    integral_ = (integral_ + e * dt_s)
                    .cwiseMax(-Eigen::Vector3d::Constant(config_.integral_limit_rad_s))
                    .cwiseMin(Eigen::Vector3d::Constant(config_.integral_limit_rad_s));
  }
  const Eigen::Vector3d alpha = -config_.kp_1_s2.cwiseProduct(e) -
                                config_.kd_1_s.cwiseProduct(w_B - w_des_B) -
                                config_.ki_1_s3.cwiseProduct(integral_);
  const Eigen::Vector3d& j = config_.vehicle.inertia_kg_m2;
  Wrench out;
  // Euler's equation: tau = J alpha + w x J w (gyroscopic term cancelled).
  out.torque_Nm_B = j.cwiseProduct(alpha) + w_B.cross(j.cwiseProduct(w_B));
  out.thrust_N = config_.vehicle.mass_kg * std::max(0.0, sp.thrust_m_s2);
  return out;
}

}  // namespace mcq::control
