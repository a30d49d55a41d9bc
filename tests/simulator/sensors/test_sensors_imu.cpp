// The simulated accelerometer: exact with zero noise (hover on Mars reads +g
// up, free fall reads zero, the body frame is the true attitude's), the
// configured bias and noise statistics, seeded, bad configuration named.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sensors/imu.hpp"

using mcq::sensors::Imu;
using mcq::sensors::ImuConfig;

namespace {
constexpr double kG = 3.721;
ImuConfig noiseless() {
  ImuConfig c;
  c.accel_bias_std_m_s2 = 0.0;
  c.accel_std_m_s2 = 0.0;
  return c;
}
}  // namespace

TEST(Imu, ZeroNoiseIsTheSpecificForceInTheBodyFrame) {
  Imu imu(noiseless());
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  // Hovering: no acceleration, the rotors hold the vehicle up against gravity.
  EXPECT_LT((imu.specificForce(Eigen::Vector3d::Zero(), level, kG) - Eigen::Vector3d(0, 0, kG)).norm(), 1e-12);
  // Free fall: the accelerometer reads nothing.
  EXPECT_LT(imu.specificForce(Eigen::Vector3d(0, 0, -kG), level, kG).norm(), 1e-12);
  // Rolled 90 deg about x and accelerating along x of W: the reading is in the
  // true body frame (W's up is body +y), and rotated back it is a - g.
  const Eigen::Quaterniond rolled(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d f = imu.specificForce(Eigen::Vector3d(1, 0, 0), rolled, kG);
  EXPECT_LT((rolled * f - Eigen::Vector3d(1, 0, kG)).norm(), 1e-12);
  EXPECT_LT((f - Eigen::Vector3d(1, kG, 0)).norm(), 1e-12);
}

TEST(Imu, BiasIsConstantAndNoiseHasConfiguredStatistics) {
  ImuConfig c;
  c.accel_bias_std_m_s2 = 0.05;
  c.accel_std_m_s2 = 0.1;
  c.seed = 7;
  Imu imu(c);
  EXPECT_GT(imu.bias().norm(), 0.0);
  const Eigen::Vector3d truth(0, 0, kG);
  const int n = 20000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d e = imu.specificForce(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), kG) - truth;
    sum += e;
    sq += (e - imu.bias()).cwiseAbs2();
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(sum[a] / n, imu.bias()[a], 4 * 0.1 / std::sqrt(n));  // the mean is the bias
    EXPECT_NEAR(std::sqrt(sq[a] / n), 0.1, 0.004);
  }
  // Biases over many seeds have the configured spread.
  double sq_b = 0.0;
  for (int s = 0; s < 2000; ++s) {
    c.seed = 100 + static_cast<unsigned>(s);
    sq_b += Imu(c).bias().squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sq_b / 2000), std::sqrt(3.0) * 0.05, 0.004);
}

TEST(Imu, DeterministicForASeed) {
  ImuConfig c;
  c.seed = 9;
  Imu a(c), b(c);
  c.seed = 10;
  Imu other(c);
  const Eigen::Vector3d acc(0.3, -0.1, 0.2);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()));
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d fa = a.specificForce(acc, q, kG), fb = b.specificForce(acc, q, kG);
    EXPECT_EQ(fa, fb);
    EXPECT_NE(fa, other.specificForce(acc, q, kG));
  }
}

TEST(Imu, BadConfigurationIsNamed) {
  ImuConfig c;
  c.accel_std_m_s2 = -1.0;
  try {
    Imu imu(c);
    FAIL() << "a negative std was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("accel_std_m_s2"), std::string::npos);
  }
  c = ImuConfig{};
  c.accel_bias_std_m_s2 = std::nan("");
  EXPECT_THROW(Imu{c}, std::invalid_argument);
}
