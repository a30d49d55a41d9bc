#pragma once
// Test harness: the control chain flying the simulator's dynamics (mcq_dynamics), no DDS.
#include <array>
#include <functional>

#include "control/attitude_controller.hpp"
#include "control/flight_controller.hpp"
#include "control/mixer.hpp"
#include "dynamics/vehicle_simulator.hpp"

namespace mcq::control::testing_support {

// The flight stack's VehicleConfig from the simulator's parameters (the two copies of
// the vehicle numbers; test_closed_loop checks they agree).
inline VehicleConfig vehicleFromSim(const dynamics::VehicleParams& p) {
  VehicleConfig v;
  v.mass_kg = p.mass_kg;
  v.arm_length_m = p.arm_m;
  v.thrust_coeff_N_s2 = p.K_T_N_s2;
  v.drag_torque_coeff_Nm_s2 = p.K_D_Nm_s2;
  v.inertia_kg_m2 = p.inertia_kg_m2.diagonal();
  v.omega_min_rad_s = p.omega_min_rad_s;
  v.omega_max_rad_s = p.omega_max_rad_s;
  v.gravity_m_s2 = p.atmosphere.g_m_s2;
  v.linear_drag_N_per_m_s = p.linear_drag_N_s_m.x();
  v.motor_tau_s = p.motor_tau_s;
  v.rotor_inertia_kg_m2 = p.rotor_inertia_kg_m2;
  return v;
}

inline dynamics::RigidBodyState hoverState(const Eigen::Vector3d& p_W,
                                           const dynamics::VehicleParams& p, double yaw = 0.0) {
  dynamics::RigidBodyState s;
  s.p_W = p_W;
  s.q_WB = quaternionFromEuler(0, 0, yaw);
  const double om = std::sqrt(p.mass_kg * p.atmosphere.g_m_s2 / (8.0 * p.K_T_N_s2));
  s.omega_rad_s.fill(om);
  return s;
}

}  // namespace mcq::control::testing_support
