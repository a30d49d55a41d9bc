#pragma once
// NMPC prediction model (paper Eq. 4), discretised by forward Euler, in the
// yaw-compensated frame C (world rotated by the current yaw; z up).
//   x = [p_C(3), v_C(3), phi, theta],  u = [T (mass-less thrust, m/s^2), phi_ref, theta_ref]
#include <Eigen/Core>

namespace mcq::control {

using NmpcState = Eigen::Matrix<double, 8, 1>;
using NmpcInput = Eigen::Vector3d;

struct NmpcModelConfig {
  double dt_s = 0.05;         // forward-Euler step of the prediction (= NMPC period)
  int horizon = 40;           // N
  double gravity_m_s2 = 3.721;
  Eigen::Vector3d drag_1_s = Eigen::Vector3d(0.02, 0.02, 0.02);  // A_x, A_y, A_z (= c/m)
  // Closed-loop attitude response phi -> K phi_ref with time constant tau; identified from
  // the attitude loop flying mcq_dynamics (docs/control.md, "Identification").
  double gain_roll = 1.0;
  double gain_pitch = 1.0;
  double tau_roll_s = 0.23;   // identified: K = 1.000, tau = 0.232 s (R^2 0.955)
  double tau_pitch_s = 0.23;
};

// x_{k+1} = zeta(x_k, u_k) (paper Eq. 4, forward Euler).
NmpcState predictStep(const NmpcModelConfig& m, const NmpcState& x, const NmpcInput& u);

}  // namespace mcq::control
