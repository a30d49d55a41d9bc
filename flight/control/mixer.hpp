#pragma once
// Control allocation: inverse of the paper's Eq. 1 (minimum-norm right pseudo-inverse
// on Omega^2) with saturation priorities thrust > roll/pitch > yaw.
#include <array>

#include "control/attitude_controller.hpp"
#include "control/vehicle_config.hpp"

namespace mcq::control {

struct MixerConfig {
  VehicleConfig vehicle;
};

struct MixerOutput {
  std::array<double, 8> omega_rad_s{};
  Eigen::Vector4d achieved = Eigen::Vector4d::Zero();  // A * Omega^2 [T, tau_phi, tau_theta, tau_psi]
  double yaw_scale = 1.0;         // fraction of the requested yaw torque kept
  double roll_pitch_scale = 1.0;  // fraction of the requested roll/pitch torque kept
  bool thrust_clamped = false;
};

class Mixer {
 public:
  explicit Mixer(MixerConfig config = {});
  MixerOutput mix(const Wrench& wrench) const;
  const AllocationMatrix& allocation() const { return a_; }
  const Eigen::Matrix<double, 8, 4>& pseudoInverse() const { return a_pinv_; }

 private:
  // Largest s in [0,1] with lo <= base + s * dir <= hi for every rotor.
  double maxScale(const Eigen::Matrix<double, 8, 1>& base,
                  const Eigen::Matrix<double, 8, 1>& dir) const;

  MixerConfig config_;
  AllocationMatrix a_;
  Eigen::Matrix<double, 8, 4> a_pinv_;
  double lo_ = 0.0, hi_ = 0.0;  // Omega^2 bounds
};

}  // namespace mcq::control
