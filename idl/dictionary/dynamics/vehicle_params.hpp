// Physical parameters of the Mars Coaxial Quadrotor (MCQ) and the Mars
// atmosphere it flies in. One consistent vehicle, derived in docs/vehicle.md.
//
// Everything is SI; the unit is in each field name. Body frame B is FLU.
#pragma once

#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace mcq::dynamics {

// Bad parameter values or files. field() names the offending field
// (dotted path for nested YAML fields, e.g. "motor.resistance_ohm").
class ParamsError : public std::runtime_error {
 public:
  ParamsError(const std::string& field, const std::string& what);
  // The same error located in a file: "FILE:LINE: vehicle params: field ...".
  ParamsError(const std::string& field, const std::string& what, const std::string& file, int line);
  const std::string& field() const { return field_; }
  const std::string& reason() const { return what_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 = unknown

 private:
  std::string field_, what_, file_;
  int line_ = 0;
};

// Mars surface atmosphere (paper Table 1).
struct Atmosphere {
  double rho_kg_m3 = 0.017;      // density
  double g_m_s2 = 3.721;         // gravity
  double p_Pa = 720.0;           // static pressure
  double T_K = 223.0;            // temperature
  double R_J_kgK = 188.9;        // specific gas constant of CO2
  double mu_Pa_s = 1.13e-5;      // dynamic viscosity
  double gamma = 1.289;          // ratio of specific heats

  double speedOfSound_m_s() const;  // sqrt(gamma R T)
};

// Brushless motor + ESC loss model (see docs/vehicle.md "Motors"):
//   I = Q_motor / k_t, P_copper = I^2 R_w, P_elec = (max(Q_motor*Omega, 0) + P_copper) / eta_esc.
// Table 1's k_t = 0.010e-3 N m/A would need 7500 A at hover torque, so a
// plausible outrunner is used instead.
struct MotorParams {
  double torque_constant_Nm_A = 0.025;  // k_t (Kv ~ 382 rpm/V)
  double resistance_ohm = 0.15;         // winding resistance R_w
  double esc_efficiency = 0.95;         // eta_esc, switching + conduction losses of the ESC
};

// Battery pack (Li-ion). State of charge is energy-based: soc = soc0 - E_used / capacity.
struct BatteryParams {
  double capacity_Wh = 60.0;        // 60 Wh ~ 0.27 kg of Li-ion cells at ~220 Wh/kg
  double avionics_power_W = 10.0;   // computer + lidar + IMU, constant draw
};

struct VehicleParams {
  double mass_kg = 2.5;
  // Body inertia about the centre of mass, body FLU axes.
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Vector3d(0.12, 0.12, 0.20).asDiagonal();
  double arm_m = 0.60;                  // d: centre to each coaxial pair
  double rotor_radius_m = 0.40;         // R_r
  // K_T, K_D and the body drag below are stated at the air density
  // coefficients_rho_kg_m3; the dynamics scale them at run time by
  // atmosphere.rho_kg_m3 / coefficients_rho_kg_m3 (thrust, rotor drag torque
  // and body drag are all proportional to the density: T = C_T rho A (Omega R)^2).
  double K_T_N_s2 = 1.6407e-5;          // T_i = K_T Omega_i^2 (Omega in rad/s), = C_T rho A R_r^2, C_T = 0.012
  double K_D_Nm_s2 = 1.06e-6;           // Q_i = K_D Omega_i^2 (aerodynamic drag torque)
  double coefficients_rho_kg_m3 = 0.017;  // density at which K_T, K_D and the body drag are given
  double rotor_inertia_kg_m2 = 4.24e-4; // J, paper Table 1 (rotor + motor rotor, about spin axis)
  double motor_tau_s = 0.05;            // first-order closed-loop speed response of motor+ESC
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 420.0;
  // Body linear drag, F_B = -diag(c) v_B (N per m/s, per body axis).
  Eigen::Vector3d linear_drag_N_s_m = Eigen::Vector3d::Constant(0.05);
  double bounding_radius_m = 1.0;                     // collision sphere
  Eigen::Vector3d p_B_lidar_m = Eigen::Vector3d(0.0, 0.0, 0.15);  // lidar mount, level
  Atmosphere atmosphere;
  MotorParams motor;
  BatteryParams battery;

  // The shared baseline of docs/vehicle.md (the member defaults above).
  static VehicleParams marsBaseline();

  // Loads a YAML file of overrides on top of marsBaseline(): every key is
  // optional, unknown keys, mistyped values and out-of-range values throw
  // ParamsError naming the field; a missing or unparsable file throws too.
  static VehicleParams fromYaml(const std::string& path);

  // Throws ParamsError naming the first field that is not physical.
  void validate() const;

  double weight_N() const { return mass_kg * atmosphere.g_m_s2; }
  // atmosphere.rho_kg_m3 / coefficients_rho_kg_m3: exactly 1 at the stated density.
  double densityRatio() const { return atmosphere.rho_kg_m3 / coefficients_rho_kg_m3; }
  // The coefficients at the current air density (what the dynamics use).
  double thrustCoefficient_N_s2() const { return K_T_N_s2 * densityRatio(); }
  double dragTorqueCoefficient_Nm_s2() const { return K_D_Nm_s2 * densityRatio(); }
  Eigen::Vector3d bodyDrag_N_s_m() const { return linear_drag_N_s_m * densityRatio(); }
  double rotorDiskArea_m2() const;
  // Rotor speed at which the 8 equal rotors carry the weight:
  // Omega_h = sqrt(m g / (8 K_T(rho)))  (paper Eq. 1 row 1 with all Omega_i equal).
  double hoverOmega_rad_s() const;
  // Ideal (momentum theory) induced power of one isolated rotor at hover,
  // P = T^1.5 / sqrt(2 rho A)  (momentum theory, Leishman ch. 2).
  double idealHoverPowerPerRotor_W() const;
};

}  // namespace mcq::dynamics
