# Mars Coaxial Quadrotor baseline (docs/vehicle.md). Every key is optional and
# overrides mcq::dynamics::VehicleParams::marsBaseline(); unknown keys are errors.
mass_kg: 2.5
inertia_kg_m2: [0.12, 0.12, 0.20]     # principal moments (or 9 numbers, row-major)
arm_m: 0.60
rotor_radius_m: 0.40
K_T_N_s2: 1.6407e-5                   # C_T rho A R^2 with C_T = 0.012
K_D_Nm_s2: 1.06e-6
coefficients_rho_kg_m3: 0.017          # the density K_T, K_D and the body drag are given at
rotor_inertia_kg_m2: 4.24e-4          # paper Table 1
motor_tau_s: 0.05
omega_min_rad_s: 0.0
omega_max_rad_s: 420.0
linear_drag_N_s_m: [0.05, 0.05, 0.05]
bounding_radius_m: 1.0
p_B_lidar_m: [0.0, 0.0, 0.15]
atmosphere:
  rho_kg_m3: 0.017
  g_m_s2: 3.721
  p_Pa: 720.0
  T_K: 223.0
  R_J_kgK: 188.9
  mu_Pa_s: 1.13e-5
  gamma: 1.289
motor:
  torque_constant_Nm_A: 0.025
  resistance_ohm: 0.15
  esc_efficiency: 0.95
battery:
  capacity_Wh: 60.0
  avionics_power_W: 10.0
