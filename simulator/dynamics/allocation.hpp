// Rotor geometry and the thrust/torque allocation of paper Eq. 1.
//
// Rotor numbering (shared baseline, "+" configuration, body FLU, arm d):
//   pair (1,2) at (-d, 0), pair (3,4) at (0, +d), pair (5,6) at (+d, 0), pair (7,8) at (0, -d).
// Index i in code is rotor number i+1. Odd rotors (1,3,5,7; index 0,2,4,6)
// spin counter-clockwise seen from above (+z_B), so their drag torque on the
// body is -K_D Omega^2 about z_B; even rotors spin clockwise (+K_D Omega^2).
#pragma once

#include <array>

#include <Eigen/Core>

#include "dynamics/vehicle_params.hpp"

namespace mcq::dynamics {

inline constexpr int kNumRotors = 8;

// Paper Eq. 1: [T, tau_phi, tau_theta, tau_psi]^T = A * [Omega_1^2 ... Omega_8^2]^T.
Eigen::Matrix<double, 4, 8> allocationMatrix(const VehicleParams& params);

// Rotor hub position in B (z = 0: the coaxial rotors share the pair's x, y).
Eigen::Vector3d rotorPosition_B(const VehicleParams& params, int index);

// Spin direction s_i along +z_B: +1 for odd rotors (index even), -1 otherwise.
// The aerodynamic drag torque on the body is -s_i K_D Omega_i^2 z_B and the
// reaction of accelerating rotor i is -s_i J dOmega_i/dt z_B.
inline double spinDirection(int index) { return (index % 2 == 0) ? 1.0 : -1.0; }

// [T, tau_phi, tau_theta, tau_psi] from rotor speeds (rad/s), paper Eq. 1.
Eigen::Vector4d rotorWrench(const VehicleParams& params, const std::array<double, 8>& omega_rad_s);

}  // namespace mcq::dynamics
