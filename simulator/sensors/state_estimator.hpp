#pragma once
// The simulated state estimate: ground truth plus configurable, seeded white
// Gaussian noise (a stand-in for a real estimator: the paper uses an estimated
// position p^B without saying where it comes from).
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mcq::sensors {

struct Estimate {
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_W{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d w_B{Eigen::Vector3d::Zero()};
};

class StateEstimator {
 public:
  struct Config {
    double pos_std_m{0.02};        // per axis
    double vel_std_m_s{0.01};      // per axis
    double att_std_rad{0.002};     // per axis of a body-frame rotation vector
    double rate_std_rad_s{0.001};  // per axis
    std::uint64_t seed{2};
  };

  // Throws std::invalid_argument naming the field for a negative std.
  explicit StateEstimator(const Config& config);

  // Truth in, noisy estimate out. All-zero stds return the truth exactly.
  Estimate estimate(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W, const Eigen::Quaterniond& q_WB,
                    const Eigen::Vector3d& w_B);

  const Config& config() const { return config_; }

 private:
  Eigen::Vector3d draw(double std_dev);

  Config config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace mcq::sensors
