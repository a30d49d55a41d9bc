// The noisy state estimate: exact with zero noise, right statistics, seeded.
#include <cmath>

#include <gtest/gtest.h>

#include "sensors/state_estimator.hpp"

using mcq::sensors::Estimate;
using mcq::sensors::StateEstimator;

namespace {
const Eigen::Vector3d kP(1, 2, 3), kV(0.5, -0.2, 0.1), kW(0.01, 0.02, -0.03);
const Eigen::Quaterniond kQ(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
}  // namespace

TEST(StateEstimator, ZeroNoiseReturnsTruth) {
  StateEstimator est({0, 0, 0, 0, 1});
  const Estimate e = est.estimate(kP, kV, kQ, kW);
  EXPECT_EQ(e.p_W, kP);
  EXPECT_EQ(e.v_W, kV);
  EXPECT_EQ(e.w_B, kW);
  EXPECT_NEAR(e.q_WB.angularDistance(kQ), 0.0, 1e-12);
}

TEST(StateEstimator, NoiseHasConfiguredStatistics) {
  StateEstimator::Config c;
  c.pos_std_m = 0.1;
  c.vel_std_m_s = 0.05;
  c.att_std_rad = 0.01;
  c.rate_std_rad_s = 0.002;
  c.seed = 3;
  StateEstimator est(c);
  const int n = 20000;
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero(), sq_p = Eigen::Vector3d::Zero();
  double sq_v = 0, sq_att = 0, sq_w = 0;
  for (int i = 0; i < n; ++i) {
    const Estimate e = est.estimate(kP, kV, kQ, kW);
    const Eigen::Vector3d dp = e.p_W - kP;
    sum_p += dp;
    sq_p += dp.cwiseAbs2();
    sq_v += (e.v_W - kV).squaredNorm();
    sq_w += (e.w_B - kW).squaredNorm();
    const double ang = e.q_WB.angularDistance(kQ);
    sq_att += ang * ang;
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(sum_p[a] / n, 0.0, 4 * 0.1 / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(sq_p[a] / n), 0.1, 0.004);
  }
  // Three independent axes: RMS of the norm is sqrt(3) sigma.
  EXPECT_NEAR(std::sqrt(sq_v / n), std::sqrt(3.0) * 0.05, 0.003);
  EXPECT_NEAR(std::sqrt(sq_w / n), std::sqrt(3.0) * 0.002, 0.0001);
  EXPECT_NEAR(std::sqrt(sq_att / n), std::sqrt(3.0) * 0.01, 0.0006);
}

TEST(StateEstimator, DeterministicForASeed) {
  StateEstimator::Config c;
  c.seed = 9;
  StateEstimator a(c), b(c);
  c.seed = 10;
  StateEstimator other(c);
  for (int i = 0; i < 10; ++i) {
    const Estimate ea = a.estimate(kP, kV, kQ, kW), eb = b.estimate(kP, kV, kQ, kW);
    EXPECT_EQ(ea.p_W, eb.p_W);
    EXPECT_EQ(ea.q_WB.coeffs(), eb.q_WB.coeffs());
    EXPECT_NE(ea.p_W, other.estimate(kP, kV, kQ, kW).p_W);
  }
}

TEST(StateEstimator, RejectsNegativeStd) {
  StateEstimator::Config c;
  c.att_std_rad = -0.1;
  try {
    StateEstimator e(c);
    FAIL() << "accepted a negative std";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("att_std_rad"), std::string::npos);
  }
}
