// Mixer: inverse of paper Eq. 1 and the saturation priorities.
#include <gtest/gtest.h>

#include <cmath>

#include "control/mixer.hpp"

using namespace mcq::control;

namespace {
Eigen::Vector4d wrenchVec(const Wrench& w) {
  return Eigen::Vector4d(w.thrust_N, w.torque_Nm_B(0), w.torque_Nm_B(1), w.torque_Nm_B(2));
}
Eigen::Matrix<double, 8, 1> omegaSq(const MixerOutput& o) {
  Eigen::Matrix<double, 8, 1> s;
  for (int i = 0; i < 8; ++i) s(i) = o.omega_rad_s[static_cast<size_t>(i)] * o.omega_rad_s[static_cast<size_t>(i)];
  return s;
}
}  // namespace

TEST(ControlMixer, AllocationMatrixMatchesPaperEq1) {
  VehicleConfig v;
  const AllocationMatrix a = allocationMatrix(v);
  // Rotor 3 (pair at +y) rolls positive, rotor 1 (pair at -x) pitches positive,
  // odd rotors yaw negative.
  EXPECT_DOUBLE_EQ(a(1, 2), v.arm_length_m * v.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(a(1, 6), -v.arm_length_m * v.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(a(2, 0), v.arm_length_m * v.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(a(2, 4), -v.arm_length_m * v.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(a(3, 0), -v.drag_torque_coeff_Nm_s2);
  EXPECT_DOUBLE_EQ(a(3, 1), v.drag_torque_coeff_Nm_s2);
  // Torque from an explicit cross product for rotor 5 at (+d, 0): tau = r x F.
  const Eigen::Vector3d tau = Eigen::Vector3d(v.arm_length_m, 0, 0).cross(Eigen::Vector3d(0, 0, 1));
  EXPECT_DOUBLE_EQ(a(1, 4), tau.x() * v.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(a(2, 4), tau.y() * v.thrust_coeff_N_s2);
}

TEST(ControlMixer, HoverGivesEqualSpeeds) {
  VehicleConfig v;
  Mixer mixer(MixerConfig{v});
  Wrench w;
  w.thrust_N = v.mass_kg * v.gravity_m_s2;
  const MixerOutput o = mixer.mix(w);
  const double omega_h = std::sqrt(w.thrust_N / (8 * v.thrust_coeff_N_s2));
  for (double om : o.omega_rad_s) EXPECT_NEAR(om, omega_h, 1e-9);
  EXPECT_NEAR(omega_h, 266.3, 0.5);  // shared baseline: hover ~266 rad/s
}

TEST(ControlMixer, InvertsAllocationWhenNotSaturated) {
  VehicleConfig v;
  Mixer mixer(MixerConfig{v});
  const AllocationMatrix a = allocationMatrix(v);
  for (int trial = 0; trial < 20; ++trial) {
    Wrench w;
    w.thrust_N = 8.0 + 0.3 * trial;
    w.torque_Nm_B = Eigen::Vector3d(0.2 * std::sin(trial), -0.25 * std::cos(1.3 * trial),
                                    0.02 * std::sin(0.7 * trial));
    const MixerOutput o = mixer.mix(w);
    EXPECT_DOUBLE_EQ(o.yaw_scale, 1.0);
    EXPECT_DOUBLE_EQ(o.roll_pitch_scale, 1.0);
    const Eigen::Vector4d got = a * omegaSq(o);
    EXPECT_LT((got - wrenchVec(w)).cwiseAbs().maxCoeff(), 1e-9) << trial;
    // Minimum norm: A+ w is orthogonal to the null space of A.
    Eigen::Matrix<double, 8, 1> null_dir;
    null_dir << 1, -1, -1, 1, 1, -1, -1, 1;  // swaps thrust within each pair... check:
    if ((a * null_dir).norm() < 1e-12) {
      EXPECT_NEAR(null_dir.dot(omegaSq(o)), 0.0, 1e-6);
    }
  }
}

TEST(ControlMixer, SaturationDropsYawBeforeRollPitch) {
  VehicleConfig v;
  Mixer mixer(MixerConfig{v});
  Wrench w;
  w.thrust_N = 15.0;
  w.torque_Nm_B = Eigen::Vector3d(1.0, 0.0, 0.5);  // roll feasible alone, yaw too much
  const MixerOutput o = mixer.mix(w);
  EXPECT_DOUBLE_EQ(o.roll_pitch_scale, 1.0);
  EXPECT_LT(o.yaw_scale, 1.0);
  EXPECT_GT(o.yaw_scale, 0.0);
  EXPECT_NEAR(o.achieved(0), 15.0, 1e-9);  // thrust kept
  EXPECT_NEAR(o.achieved(1), 1.0, 1e-9);   // roll kept
  EXPECT_NEAR(o.achieved(3), 0.5 * o.yaw_scale, 1e-9);
  const double hi = v.omega_max_rad_s;
  double top = 0;
  for (double om : o.omega_rad_s) {
    EXPECT_LE(om, hi + 1e-9);
    top = std::max(top, om);
  }
  EXPECT_NEAR(top, hi, 1e-6);  // uses the limit exactly (largest feasible yaw)
}

TEST(ControlMixer, SaturationScalesRollPitchKeepingThrustAndDirection) {
  VehicleConfig v;
  Mixer mixer(MixerConfig{v});
  Wrench w;
  w.thrust_N = 12.0;
  w.torque_Nm_B = Eigen::Vector3d(3.0, -4.0, 0.05);  // far beyond what the rotors can do
  const MixerOutput o = mixer.mix(w);
  EXPECT_DOUBLE_EQ(o.yaw_scale, 0.0);
  EXPECT_GT(o.roll_pitch_scale, 0.0);
  EXPECT_LT(o.roll_pitch_scale, 1.0);
  EXPECT_NEAR(o.achieved(0), 12.0, 1e-9);
  EXPECT_NEAR(o.achieved(1) / o.achieved(2), 3.0 / -4.0, 1e-9);  // direction preserved
  EXPECT_NEAR(o.achieved(3), 0.0, 1e-12);
}

TEST(ControlMixer, ThrustClampedLast) {
  VehicleConfig v;
  Mixer mixer(MixerConfig{v});
  Wrench w;
  w.thrust_N = 100.0;  // > 8 K_T Omega_max^2 = 23.1 N
  w.torque_Nm_B = Eigen::Vector3d(0.1, 0.0, 0.0);
  const MixerOutput o = mixer.mix(w);
  EXPECT_TRUE(o.thrust_clamped);
  for (double om : o.omega_rad_s) EXPECT_NEAR(om, v.omega_max_rad_s, 1e-9);
  w.thrust_N = -5.0;
  const MixerOutput z = mixer.mix(w);
  for (double om : z.omega_rad_s) EXPECT_NEAR(om, 0.0, 1e-12);
}
