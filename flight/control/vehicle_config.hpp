#pragma once
// The flight stack's own copy of the vehicle numbers (shared baseline, docs/vehicle.md).
// The simulator keeps its own copy; the two are compared in tests, never shared in code.
#include <Eigen/Core>

namespace mcq::control {

struct VehicleConfig {
  double mass_kg = 2.5;
  double arm_length_m = 0.60;                 // d in paper Eq. 1
  double thrust_coeff_N_s2 = 1.6407e-5;       // K_T = C_T rho pi R_r^4, C_T = 0.012 (T_i = K_T Omega_i^2)
  double drag_torque_coeff_Nm_s2 = 1.06e-6;   // K_D: yaw torque = +-K_D * Omega_i^2
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d(0.12, 0.12, 0.20);  // body diag
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 420.0;
  double gravity_m_s2 = 3.721;                // Mars
  double linear_drag_N_per_m_s = 0.05;        // body linear drag (isotropic)
  // Motors (docs/vehicle.md "Motors"): first-order speed response of motor + ESC,
  // dOmega/dt = (Omega_cmd - Omega) / tau_m, and the spinning parts' inertia about
  // the rotor axis (paper Table 1). Only the IMU-loss attitude predictor uses them.
  double motor_tau_s = 0.05;
  double rotor_inertia_kg_m2 = 4.24e-4;
};

using AllocationMatrix = Eigen::Matrix<double, 4, 8>;

// Paper Eq. 1: [T, tau_phi, tau_theta, tau_psi]' = A * [Omega_1^2 ... Omega_8^2]'.
// Pairs (1,2) at (-d,0), (3,4) at (0,+d), (5,6) at (+d,0), (7,8) at (0,-d) in FLU;
// odd rotors give -K_D Omega^2 yaw torque, even rotors +K_D Omega^2.
AllocationMatrix allocationMatrix(const VehicleConfig& vehicle);

}  // namespace mcq::control
