#include "dynamics/allocation.hpp"

#include <stdexcept>

namespace mcq::dynamics {

Eigen::Matrix<double, 4, 8> allocationMatrix(const VehicleParams& params) {
  const double kt = params.thrustCoefficient_N_s2();
  const double dkt = params.arm_m * kt;
  const double kd = params.dragTorqueCoefficient_Nm_s2();
  Eigen::Matrix<double, 4, 8> A;
  // paper Eq. 1, row by row, rotors 1..8
  A << kt,  kt,  kt,  kt,  kt,  kt,  kt,   kt,
       0.0, 0.0, dkt, dkt, 0.0, 0.0, -dkt, -dkt,
       dkt, dkt, 0.0, 0.0, -dkt, -dkt, 0.0, 0.0,
       -kd, kd,  -kd, kd,  -kd, kd,  -kd,  kd;
  return A;
}

Eigen::Vector3d rotorPosition_B(const VehicleParams& params, int index) {
  const double d = params.arm_m;
  switch (index / 2) {
    case 0: return {-d, 0.0, 0.0};
    case 1: return {0.0, d, 0.0};
    case 2: return {d, 0.0, 0.0};
    case 3: return {0.0, -d, 0.0};
    default: throw std::out_of_range("rotorPosition_B: rotor index must be 0..7");
  }
}

Eigen::Vector4d rotorWrench(const VehicleParams& params, const std::array<double, 8>& omega_rad_s) {
  Eigen::Matrix<double, 8, 1> w2;
  for (int i = 0; i < kNumRotors; ++i) {
    w2[i] = omega_rad_s[static_cast<std::size_t>(i)] * omega_rad_s[static_cast<std::size_t>(i)];
  }
  return allocationMatrix(params) * w2;
}

}  // namespace mcq::dynamics
