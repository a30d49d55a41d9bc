// Per-rotor aerodynamics, motor dynamics and electrical power.
#pragma once

#include "dynamics/vehicle_params.hpp"

namespace mcq::dynamics {

struct RotorLoads {
  double thrust_N = 0.0;          // T = K_T(rho) Omega^2 (paper Eq. 1 row 1), K_T(rho) = K_T rho / rho_coefficients
  double drag_torque_Nm = 0.0;    // Q_aero = K_D(rho) Omega^2 (paper Eq. 1 row 4)
  double motor_torque_Nm = 0.0;   // Q_m = Q_aero + J dOmega/dt (torque the motor applies)
  double electrical_power_W = 0.0;
};

// First-order speed response of the motor + ESC speed loop:
// dOmega/dt = (Omega_cmd - Omega) / tau_m.
inline double rotorAcceleration_rad_s2(const VehicleParams& p, double omega_rad_s,
                                       double omega_cmd_rad_s) {
  return (omega_cmd_rad_s - omega_rad_s) / p.motor_tau_s;
}

// Loads and electrical power of one rotor at speed omega with acceleration
// omega_dot. Power model (docs/vehicle.md "Motors"):
//   P_shaft = Q_m Omega, I = Q_m / k_t, P_cu = I^2 R_w,
//   P_elec  = (max(P_shaft, 0) + P_cu) / eta_esc   (no regenerative braking).
RotorLoads rotorLoads(const VehicleParams& p, double omega_rad_s, double omega_dot_rad_s2);

}  // namespace mcq::dynamics
