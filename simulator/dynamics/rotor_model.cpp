#include "dynamics/rotor_model.hpp"

#include <algorithm>
#include <cmath>

namespace mcq::dynamics {

RotorLoads rotorLoads(const VehicleParams& p, double omega_rad_s, double omega_dot_rad_s2) {
  RotorLoads l;
  // |Omega| Omega keeps the sign right should a speed ever dip below zero.
  const double w2 = std::abs(omega_rad_s) * omega_rad_s;
  l.thrust_N = p.thrustCoefficient_N_s2() * w2;
  l.drag_torque_Nm = p.dragTorqueCoefficient_Nm_s2() * w2;
  l.motor_torque_Nm = l.drag_torque_Nm + p.rotor_inertia_kg_m2 * omega_dot_rad_s2;
  const double shaft_W = l.motor_torque_Nm * omega_rad_s;
  const double current_A = l.motor_torque_Nm / p.motor.torque_constant_Nm_A;
  const double copper_W = current_A * current_A * p.motor.resistance_ohm;
  l.electrical_power_W = (std::max(shaft_W, 0.0) + copper_W) / p.motor.esc_efficiency;
  return l;
}

}  // namespace mcq::dynamics
