#include "dynamics/vehicle_params.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace mcq::dynamics {

ParamsError::ParamsError(const std::string& field, const std::string& what)
    : std::runtime_error("vehicle params: field '" + field + "': " + what), field_(field), what_(what) {}

ParamsError::ParamsError(const std::string& field, const std::string& what, const std::string& file, int line)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": vehicle params: field '" +
                         field + "': " + what),
      field_(field),
      what_(what),
      file_(file),
      line_(line) {}

double Atmosphere::speedOfSound_m_s() const { return std::sqrt(gamma * R_J_kgK * T_K); }

VehicleParams VehicleParams::marsBaseline() { return VehicleParams{}; }

double VehicleParams::rotorDiskArea_m2() const {
  return M_PI * rotor_radius_m * rotor_radius_m;
}

double VehicleParams::hoverOmega_rad_s() const {
  // paper Eq. 1 row 1: m g = K_T * 8 * Omega_h^2
  return std::sqrt(weight_N() / (8.0 * thrustCoefficient_N_s2()));
}

double VehicleParams::idealHoverPowerPerRotor_W() const {
  const double T_N = weight_N() / 8.0;
  return std::pow(T_N, 1.5) / std::sqrt(2.0 * atmosphere.rho_kg_m3 * rotorDiskArea_m2());
}

namespace {

void requirePositive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw ParamsError(field, "must be a finite value > 0, got " + std::to_string(v));
  }
}

void requireNonNegative(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0) {
    throw ParamsError(field, "must be a finite value >= 0, got " + std::to_string(v));
  }
}

void requireFinite(const Eigen::Vector3d& v, const char* field) {
  if (!v.allFinite()) throw ParamsError(field, "must be finite");
}

}  // namespace

void VehicleParams::validate() const {
  requirePositive(mass_kg, "mass_kg");
  if (!inertia_kg_m2.allFinite()) throw ParamsError("inertia_kg_m2", "must be finite");
  if (!inertia_kg_m2.isApprox(inertia_kg_m2.transpose(), 1e-12)) {
    throw ParamsError("inertia_kg_m2", "must be symmetric");
  }
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia_kg_m2);
    if (es.eigenvalues().minCoeff() <= 0.0) {
      throw ParamsError("inertia_kg_m2", "must be positive definite");
    }
  }
  requirePositive(arm_m, "arm_m");
  requirePositive(rotor_radius_m, "rotor_radius_m");
  // Neighbouring coaxial pairs are d*sqrt(2) apart; rotors may not overlap.
  if (2.0 * rotor_radius_m > std::sqrt(2.0) * arm_m) {
    throw ParamsError("rotor_radius_m", "rotor discs of neighbouring arms overlap (2 R_r > sqrt(2) d)");
  }
  requirePositive(K_T_N_s2, "K_T_N_s2");
  // Table 1's K_T = 0.6 in rad/s units would lift 42 kN per rotor at hover speed.
  if (K_T_N_s2 > 1e-2) {
    throw ParamsError("K_T_N_s2", "implausibly large for Omega in rad/s (see docs/vehicle.md)");
  }
  requirePositive(K_D_Nm_s2, "K_D_Nm_s2");
  if (K_D_Nm_s2 > K_T_N_s2 * rotor_radius_m) {
    throw ParamsError("K_D_Nm_s2", "drag torque larger than thrust times rotor radius is unphysical");
  }
  requirePositive(coefficients_rho_kg_m3, "coefficients_rho_kg_m3");
  requirePositive(rotor_inertia_kg_m2, "rotor_inertia_kg_m2");
  requirePositive(motor_tau_s, "motor_tau_s");
  requireNonNegative(omega_min_rad_s, "omega_min_rad_s");
  requirePositive(omega_max_rad_s, "omega_max_rad_s");
  if (omega_min_rad_s >= omega_max_rad_s) {
    throw ParamsError("omega_max_rad_s", "must be greater than omega_min_rad_s");
  }
  requireFinite(linear_drag_N_s_m, "linear_drag_N_s_m");
  if (linear_drag_N_s_m.minCoeff() < 0.0) throw ParamsError("linear_drag_N_s_m", "must be >= 0");
  requirePositive(bounding_radius_m, "bounding_radius_m");
  requireFinite(p_B_lidar_m, "p_B_lidar_m");

  requirePositive(atmosphere.rho_kg_m3, "atmosphere.rho_kg_m3");
  requirePositive(atmosphere.g_m_s2, "atmosphere.g_m_s2");
  requirePositive(atmosphere.p_Pa, "atmosphere.p_Pa");
  requirePositive(atmosphere.T_K, "atmosphere.T_K");
  requirePositive(atmosphere.R_J_kgK, "atmosphere.R_J_kgK");
  requirePositive(atmosphere.mu_Pa_s, "atmosphere.mu_Pa_s");
  requirePositive(atmosphere.gamma, "atmosphere.gamma");
  if (atmosphere.gamma <= 1.0) throw ParamsError("atmosphere.gamma", "must be > 1");

  requirePositive(motor.torque_constant_Nm_A, "motor.torque_constant_Nm_A");
  requireNonNegative(motor.resistance_ohm, "motor.resistance_ohm");
  requirePositive(motor.esc_efficiency, "motor.esc_efficiency");
  if (motor.esc_efficiency > 1.0) throw ParamsError("motor.esc_efficiency", "must be <= 1");

  requirePositive(battery.capacity_Wh, "battery.capacity_Wh");
  requireNonNegative(battery.avionics_power_W, "battery.avionics_power_W");

  // The vehicle must be able to hover with margin.
  if (hoverOmega_rad_s() >= omega_max_rad_s) {
    throw ParamsError("omega_max_rad_s", "vehicle cannot hover: hover speed " +
                                             std::to_string(hoverOmega_rad_s()) +
                                             " rad/s exceeds the limit");
  }
}

}  // namespace mcq::dynamics
