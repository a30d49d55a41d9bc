#pragma once
// The simulated accelerometer: the specific force (acceleration minus
// gravity) in the body frame, with a constant seeded bias per axis and white
// Gaussian noise per sample. Attitude and rate of the IMU sample come from the
// AHRS, which the StateEstimator's noisy attitude and rate stand for.
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mcq::sensors {

struct ImuConfig {
  // ~1 mg residual bias after the estimator's calibration; on Mars (3.72 m/s^2)
  // it also stands for an AHRS tilt error of ~0.15 deg, which dead reckoning
  // turns into the same horizontal acceleration error.
  double accel_bias_std_m_s2{0.01};  // per axis, drawn once per run
  double accel_std_m_s2{0.02};       // per axis, per sample
  std::uint64_t seed{4};
};

class Imu {
 public:
  // Throws std::invalid_argument naming the field for a negative or non-finite std.
  explicit Imu(const ImuConfig& config);

  // f_B = R_WB^T (a_W - g_W) + bias + noise, with g_W = (0, 0, -gravity);
  // a_W is the true acceleration, q_WB the true attitude.
  Eigen::Vector3d specificForce(const Eigen::Vector3d& a_W, const Eigen::Quaterniond& q_WB,
                                double gravity_m_s2);

  const Eigen::Vector3d& bias() const { return bias_; }
  const ImuConfig& config() const { return config_; }

 private:
  ImuConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d bias_{Eigen::Vector3d::Zero()};
};

}  // namespace mcq::sensors
