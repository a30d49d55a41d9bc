// Attitude controller and yaw reference (open-loop properties; closed loop in test_closed_loop).
#include <gtest/gtest.h>

#include <cmath>

#include "control/attitude_controller.hpp"
#include "control/yaw_reference.hpp"

using namespace mcq::control;

TEST(ControlAttitude, EulerRoundTrip) {
  const Eigen::Quaterniond q = quaternionFromEuler(0.2, -0.1, 2.5);
  const Eigen::Vector3d e = eulerFromQuaternion(q);
  EXPECT_NEAR(e(0), 0.2, 1e-12);
  EXPECT_NEAR(e(1), -0.1, 1e-12);
  EXPECT_NEAR(e(2), 2.5, 1e-12);
}

TEST(ControlAttitude, TorqueOpposesErrorAndThrustIsMassTimesT) {
  AttitudeControllerConfig cfg;
  AttitudeController ctl(cfg);
  AttitudeSetpoint sp;
  sp.thrust_m_s2 = 3.721;
  sp.roll_rad = 0.1;  // want +roll, at level: positive roll torque
  const Wrench w = ctl.update(sp, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.005);
  EXPECT_NEAR(w.thrust_N, cfg.vehicle.mass_kg * 3.721, 1e-12);
  // Small angle: tau = J kp * e with e ~ 2 sin(0.05) = 0.09996
  EXPECT_NEAR(w.torque_Nm_B.x(), cfg.vehicle.inertia_kg_m2.x() * cfg.kp_1_s2.x() * 2 * std::sin(0.05), 1e-9);
  EXPECT_NEAR(w.torque_Nm_B.y(), 0.0, 1e-12);
  // Rate damping: a positive roll rate gives a negative torque at zero error.
  AttitudeSetpoint level;
  level.thrust_m_s2 = 3.721;
  const Wrench d = ctl.update(level, Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.5, 0, 0), 0.005);
  EXPECT_NEAR(d.torque_Nm_B.x(), -cfg.vehicle.inertia_kg_m2.x() * cfg.kd_1_s.x() * 0.5, 1e-9);
}

TEST(ControlAttitude, YawErrorUsesShortestWay) {
  AttitudeController ctl;
  AttitudeSetpoint sp;
  sp.thrust_m_s2 = 3.7;
  sp.yaw_rad = -3.0;  // current yaw +3.0: shortest way is +0.28 rad (through pi)
  const Wrench w = ctl.update(sp, quaternionFromEuler(0, 0, 3.0), Eigen::Vector3d::Zero(), 0.005);
  EXPECT_GT(w.torque_Nm_B.z(), 0.0);
}

TEST(ControlYawReference, RateAndAccelerationLimitedAndReachesTarget) {
  YawReferenceConfig cfg;
  cfg.max_rate_rad_s = 0.5;
  cfg.max_accel_rad_s2 = 1.0;
  YawReference yaw(cfg);
  yaw.reset(3.0);
  double prev_rate = 0.0;
  double yaw_prev = 3.0;
  for (int i = 0; i < 2000; ++i) {
    const YawSetpoint s = yaw.update(-2.5, 0.005);  // shortest way: +0.78 rad through pi
    EXPECT_LE(std::abs(s.yaw_rate_rad_s), 0.5 + 1e-12);
    EXPECT_LE(std::abs(s.yaw_rate_rad_s - prev_rate), 1.0 * 0.005 + 1e-12);
    EXPECT_GE(s.yaw_rate_rad_s, -1.0 * 0.005);  // the short (positive) way; at most one
                                                // acceleration step of settling
    prev_rate = s.yaw_rate_rad_s;
    yaw_prev = s.yaw_rad;
  }
  EXPECT_NEAR(wrapAngle(yaw_prev - (-2.5)), 0.0, 1e-3);
  EXPECT_NEAR(prev_rate, 0.0, 1e-2);
}
