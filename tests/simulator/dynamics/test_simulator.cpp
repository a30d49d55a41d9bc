// VehicleSimulator: analytic hover, free fall, yaw sign, gyroscopic reaction,
// energy, command checks and ground support.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "dynamics/allocation.hpp"
#include "dynamics/rotor_model.hpp"
#include "dynamics/vehicle_simulator.hpp"

namespace mcq::dynamics {
namespace {

constexpr double kDt = 0.005;

std::array<double, 8> filled(double w) {
  std::array<double, 8> a{};
  a.fill(w);
  return a;
}

// Even rotors (index 1,3,5,7) at Omega_h^2 + delta, odd at Omega_h^2 - delta:
// same total thrust, yaw torque 8 K_D delta > 0 (paper Eq. 1 row 4).
std::array<double, 8> yawCommand(const VehicleParams& p, double delta_rad2_s2) {
  const double h2 = p.hoverOmega_rad_s() * p.hoverOmega_rad_s();
  std::array<double, 8> a{};
  for (int i = 0; i < 8; ++i) {
    a[static_cast<std::size_t>(i)] = std::sqrt(h2 + (i % 2 == 1 ? delta_rad2_s2 : -delta_rad2_s2));
  }
  return a;
}

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

void run(VehicleSimulator& sim, double duration_s) {
  const int n = static_cast<int>(std::lround(duration_s / kDt));
  for (int k = 0; k < n; ++k) sim.step(kDt);
}

VehicleSimulator::Config noDragConfig() {
  VehicleSimulator::Config c;
  c.vehicle.linear_drag_N_s_m.setZero();
  return c;
}

// Tight tolerances so analytic comparisons test the model, not the default
// error control (rel 1e-6 gives ~1e-6 relative global error).
VehicleSimulator::Config tight(VehicleSimulator::Config c) {
  c.rel_tol = 1e-10;
  c.abs_tol = 1e-12;
  return c;
}

TEST(DynamicsSimulator, HoverIsAnEquilibriumAtTheAnalyticSpeed) {
  VehicleSimulator sim;
  const VehicleParams& p = sim.config().vehicle;
  const double wh = p.hoverOmega_rad_s();
  RigidBodyState s;
  s.p_W = {1.0, 2.0, 5.0};
  s.omega_rad_s = filled(wh);
  sim.reset(s);
  run(sim, 10.0);
  EXPECT_NEAR(sim.time_s(), 10.0, 1e-9);
  EXPECT_LT((sim.state().p_W - s.p_W).norm(), 1e-6);
  EXPECT_LT(sim.state().v_W.norm(), 1e-7);
  EXPECT_LT(sim.state().w_B.norm(), 1e-9);
  EXPECT_NEAR(sim.state().omega_rad_s[3], wh, 1e-9);
  const Eigen::Vector3d f = sim.specificForce_B();
  EXPECT_NEAR(f.z(), p.atmosphere.g_m_s2, 1e-9);
  EXPECT_NEAR(f.head<2>().norm(), 0.0, 1e-9);
  EXPECT_FALSE(sim.landed());
}

TEST(DynamicsSimulator, HoverEnergyMatchesPowerModel) {
  VehicleSimulator sim;
  const VehicleParams& p = sim.config().vehicle;
  const double wh = p.hoverOmega_rad_s();
  RigidBodyState s;
  s.omega_rad_s = filled(wh);
  sim.reset(s);
  run(sim, 10.0);
  // Per rotor: (K_D w^3 + (K_D w^2 / k_t)^2 R) / eta_esc; plus avionics.
  const double Q = p.K_D_Nm_s2 * wh * wh;
  const double I = Q / p.motor.torque_constant_Nm_A;
  const double P_rotor = (Q * wh + I * I * p.motor.resistance_ohm) / p.motor.esc_efficiency;
  const double P_total = 8.0 * P_rotor + p.battery.avionics_power_W;
  EXPECT_NEAR(sim.energy().rotor_power_W[0], P_rotor, 1e-9);
  EXPECT_NEAR(sim.energy().total_power_W, P_total, 1e-8);
  EXPECT_NEAR(sim.energy().energy_used_J, 10.0 * P_total, 1e-5 * 10.0 * P_total);
  const double cap_J = p.battery.capacity_Wh * 3600.0;
  EXPECT_DOUBLE_EQ(sim.energy().battery_capacity_J, cap_J);
  EXPECT_NEAR(sim.energy().soc, 1.0 - 10.0 * P_total / cap_J, 1e-6);
  // The baseline hovers on 160-190 W (docs/vehicle.md).
  EXPECT_GT(P_total, 160.0);
  EXPECT_LT(P_total, 190.0);
}

// Thrust, rotor drag torque and body drag follow the density at run time:
// T = K_T (rho / rho0) Omega^2. Halving the density at the same rotor speeds
// halves the thrust (the specific force drops from g to g/2), the aerodynamic
// rotor power and the body drag; at the stated density nothing changes.
TEST(DynamicsSimulator, HalvingAirDensityHalvesThrustDragAndRotorPower) {
  const VehicleParams base = VehicleParams::marsBaseline();
  const double wh = base.hoverOmega_rad_s();
  RigidBodyState s;
  s.p_W = {0.0, 0.0, 50.0};
  s.omega_rad_s = filled(wh);
  VehicleSimulator full, half;
  full.reset(s);
  half.reset(s);
  EXPECT_DOUBLE_EQ(half.airDensity(), 0.017);
  half.setAirDensity(0.0085);
  EXPECT_DOUBLE_EQ(half.airDensity(), 0.0085);
  const double g = base.atmosphere.g_m_s2;
  EXPECT_NEAR(full.specificForce_B().z(), g, 1e-12);
  EXPECT_NEAR(half.specificForce_B().z(), 0.5 * g, 1e-12);
  EXPECT_NEAR(half.acceleration_W().z(), -0.5 * g, 1e-12);
  run(full, 0.5);
  run(half, 0.5);
  EXPECT_NEAR(full.state().v_W.z(), 0.0, 1e-7);
  EXPECT_NEAR(half.state().v_W.z(), -0.5 * g * 0.5, 1e-2);  // body drag is small over 0.5 s

  // Rotor loads: thrust and drag torque halve at the same speed.
  VehicleParams thin = base;
  thin.atmosphere.rho_kg_m3 = 0.0085;
  const RotorLoads lf = rotorLoads(base, wh, 0.0), lh = rotorLoads(thin, wh, 0.0);
  EXPECT_NEAR(lh.thrust_N, 0.5 * lf.thrust_N, 1e-15);
  EXPECT_NEAR(lh.drag_torque_Nm, 0.5 * lf.drag_torque_Nm, 1e-15);
  EXPECT_LT(lh.electrical_power_W, 0.6 * lf.electrical_power_W);
  EXPECT_NEAR(thin.bodyDrag_N_s_m().x(), 0.5 * base.linear_drag_N_s_m.x(), 1e-15);
  // At the stated density the coefficients are the stated ones, bit for bit.
  EXPECT_EQ(base.thrustCoefficient_N_s2(), base.K_T_N_s2);
  EXPECT_EQ(base.dragTorqueCoefficient_Nm_s2(), base.K_D_Nm_s2);
  EXPECT_THROW(half.setAirDensity(0.0), DynamicsError);
  EXPECT_THROW(half.setAirDensity(std::nan("")), DynamicsError);
}

TEST(DynamicsSimulator, FreeFallMatchesHalfGTSquared) {
  VehicleSimulator sim(tight(noDragConfig()));
  RigidBodyState s;
  s.p_W = {0.0, 0.0, 100.0};
  s.v_W = {0.5, 0.0, 0.0};
  sim.reset(s);
  const double g = sim.config().vehicle.atmosphere.g_m_s2;
  run(sim, 3.0);
  EXPECT_NEAR(sim.state().p_W.z(), 100.0 - 0.5 * g * 9.0, 1e-6);
  EXPECT_NEAR(sim.state().v_W.z(), -g * 3.0, 1e-7);
  EXPECT_NEAR(sim.state().p_W.x(), 1.5, 1e-7);
  EXPECT_LT(sim.specificForce_B().norm(), 1e-12);  // an accelerometer in free fall reads 0

  // Default tolerances: still within 1e-6 relative.
  VehicleSimulator coarse(noDragConfig());
  coarse.reset(s);
  run(coarse, 3.0);
  EXPECT_NEAR(coarse.state().p_W.z(), 100.0 - 0.5 * g * 9.0, 1e-6 * 100.0);
}

TEST(DynamicsSimulator, FreeFallWithLinearDragMatchesAnalytic) {
  VehicleSimulator sim(tight(VehicleSimulator::Config{}));  // baseline drag c = 0.05 N s/m
  RigidBodyState s;
  s.p_W = {0.0, 0.0, 100.0};
  sim.reset(s);
  const VehicleParams& p = sim.config().vehicle;
  const double g = p.atmosphere.g_m_s2;
  const double tau = p.mass_kg / p.linear_drag_N_s_m.z();  // m / c
  const double t = 4.0;
  run(sim, t);
  // z(t) = z0 - g tau (t - tau (1 - e^{-t/tau})), v = -g tau (1 - e^{-t/tau})
  const double e = std::exp(-t / tau);
  EXPECT_NEAR(sim.state().v_W.z(), -g * tau * (1.0 - e), 1e-6);
  EXPECT_NEAR(sim.state().p_W.z(), 100.0 - g * tau * (t - tau * (1.0 - e)), 1e-5);
  // and it is measurably different from the drag-free fall
  EXPECT_GT(sim.state().p_W.z() - (100.0 - 0.5 * g * t * t), 0.05);
}

TEST(DynamicsSimulator, RotorSpeedIsFirstOrder) {
  VehicleSimulator sim(tight(VehicleSimulator::Config{}));
  const VehicleParams& p = sim.config().vehicle;
  const double w0 = p.hoverOmega_rad_s();
  RigidBodyState s;
  s.p_W.z() = 10.0;
  s.omega_rad_s = filled(w0);
  sim.reset(s);
  ASSERT_TRUE(sim.setRotorCommand(filled(w0 + 30.0)));
  run(sim, 0.1);
  const double expected = w0 + 30.0 * (1.0 - std::exp(-0.1 / p.motor_tau_s));
  for (double w : sim.state().omega_rad_s) EXPECT_NEAR(w, expected, 1e-6);
  EXPECT_GT(sim.state().v_W.z(), 0.0);  // more thrust: climbing
}

TEST(DynamicsSimulator, YawTorqueFromDifferentialDragTurnsCounterClockwise) {
  VehicleSimulator sim;
  const VehicleParams& p = sim.config().vehicle;
  const double delta = 0.1 * p.hoverOmega_rad_s() * p.hoverOmega_rad_s();
  RigidBodyState s;
  s.p_W.z() = 10.0;
  s.omega_rad_s = yawCommand(p, delta);  // already at speed: no reaction transient
  sim.reset(s);
  const double t = 2.0;
  run(sim, t);
  const double tau = 8.0 * p.K_D_Nm_s2 * delta;  // paper Eq. 1 row 4
  const double Izz = p.inertia_kg_m2(2, 2);
  EXPECT_GT(sim.state().w_B.z(), 0.0);
  EXPECT_NEAR(sim.state().w_B.z(), tau / Izz * t, 1e-6 * tau / Izz * t + 1e-9);
  EXPECT_NEAR(yawOf(sim.state().q_WB), 0.5 * tau / Izz * t * t, 1e-5);
  EXPECT_LT(std::abs(sim.state().p_W.z() - 10.0), 1e-6);  // thrust unchanged
}

// With (almost) no aerodynamic drag torque the only yaw torque is the
// reaction of accelerating the rotors: body + rotor angular momentum about z
// is conserved, Izz w_z = -J sum_i s_i (Omega_i(t) - Omega_i(0)).
TEST(DynamicsSimulator, RotorAccelerationReactionConservesAngularMomentum) {
  VehicleSimulator::Config c;
  c.vehicle.K_D_Nm_s2 = 1e-15;
  VehicleSimulator sim(c);
  const VehicleParams& p = sim.config().vehicle;
  RigidBodyState s;
  s.p_W.z() = 10.0;
  s.omega_rad_s = filled(p.hoverOmega_rad_s());
  sim.reset(s);
  ASSERT_TRUE(sim.setRotorCommand(yawCommand(p, 0.2 * p.hoverOmega_rad_s() * p.hoverOmega_rad_s())));
  run(sim, 0.2);
  double h_rotor_change = 0.0;
  for (int i = 0; i < 8; ++i) {
    h_rotor_change += spinDirection(i) * p.rotor_inertia_kg_m2 *
                      (sim.state().omega_rad_s[static_cast<std::size_t>(i)] - s.omega_rad_s[static_cast<std::size_t>(i)]);
  }
  EXPECT_LT(h_rotor_change, 0.0);  // the clockwise (even) rotors sped up
  EXPECT_NEAR(p.inertia_kg_m2(2, 2) * sim.state().w_B.z(), -h_rotor_change, 1e-8);
  EXPECT_GT(sim.state().w_B.z(), 0.0);
}

// Gyroscopic coupling: with a net rotor angular momentum h_r = J sum s_i Omega_i
// along z_B, a roll rate w_x precesses into pitch: I_yy dw_y/dt = w_x h_r
// (from I dw/dt = tau - w x (I w + h_r)).
TEST(DynamicsSimulator, SpinningRotorsCoupleRollIntoPitch) {
  VehicleSimulator::Config c = tight(VehicleSimulator::Config{});
  c.vehicle.K_D_Nm_s2 = 1e-15;  // no drag torque: rotor speeds differ without yawing
  VehicleSimulator sim(c);
  const VehicleParams& p = sim.config().vehicle;
  RigidBodyState s;
  s.p_W.z() = 10.0;
  s.w_B = {0.5, 0.0, 0.0};
  s.omega_rad_s = yawCommand(p, 0.2 * p.hoverOmega_rad_s() * p.hoverOmega_rad_s());
  double h_r = 0.0;
  for (int i = 0; i < 8; ++i) {
    h_r += spinDirection(i) * p.rotor_inertia_kg_m2 * s.omega_rad_s[static_cast<std::size_t>(i)];
  }
  ASSERT_LT(h_r, -1e-3);  // the clockwise (even) rotors are faster
  sim.reset(s);
  const double t = 0.01;
  sim.step(t);
  const double expected = 0.5 * h_r / p.inertia_kg_m2(1, 1) * t;
  EXPECT_LT(sim.state().w_B.y(), 0.0);
  EXPECT_NEAR(sim.state().w_B.y(), expected, 0.01 * std::abs(expected));
}

TEST(DynamicsSimulator, YawTurnCostsMoreEnergyThanStraightFlight) {
  const VehicleParams p = VehicleParams::marsBaseline();
  RigidBodyState s;
  s.p_W.z() = 10.0;
  s.v_W.x() = 1.0;
  s.omega_rad_s = filled(p.hoverOmega_rad_s());
  const double delta = 0.15 * p.hoverOmega_rad_s() * p.hoverOmega_rad_s();

  VehicleSimulator straight;
  straight.reset(s);
  run(straight, 4.0);

  VehicleSimulator turn;
  turn.reset(s);
  ASSERT_TRUE(turn.setRotorCommand(yawCommand(p, delta)));
  run(turn, 1.0);
  ASSERT_TRUE(turn.setRotorCommand(yawCommand(p, -delta)));
  run(turn, 1.0);
  ASSERT_TRUE(turn.setRotorCommand(filled(p.hoverOmega_rad_s())));
  run(turn, 2.0);

  EXPECT_GT(std::abs(yawOf(turn.state().q_WB)), 0.3);  // it really turned (> 17 deg)
  EXPECT_NEAR(yawOf(straight.state().q_WB), 0.0, 1e-9);
  const double e_straight = straight.energy().energy_used_J;
  const double e_turn = turn.energy().energy_used_J;
  EXPECT_GT(e_turn, e_straight * 1.002) << "straight " << e_straight << " J, turn " << e_turn << " J";
  std::printf("[ energy   ] 4 s straight %.1f J, 4 s with yaw turn of %.1f deg %.1f J (+%.2f %%)\n",
              e_straight, std::abs(yawOf(turn.state().q_WB)) * 180.0 / M_PI, e_turn,
              100.0 * (e_turn / e_straight - 1.0));
  EXPECT_LT(turn.energy().soc, straight.energy().soc);
}

// Runs `sims` in lockstep for 2 s with a new command every 5 ms:
// cmd_i = Omega_h (1 + amp sin(freq t + 0.7 i)), plus an optional +-10 % yaw
// step between 0.5 s and 1 s.
void runCommanded(std::initializer_list<VehicleSimulator*> sims, double amp, double freq,
                  bool yaw_step) {
  const double wh = VehicleParams::marsBaseline().hoverOmega_rad_s();
  RigidBodyState s;
  s.p_W.z() = 10.0;
  s.omega_rad_s = filled(wh);
  for (VehicleSimulator* sim : sims) sim->reset(s);
  for (int k = 0; k < 400; ++k) {
    const double t = k * kDt;
    const double step = (yaw_step && k >= 100 && k < 200) ? 0.1 : 0.0;
    std::array<double, 8> cmd{};
    for (int i = 0; i < 8; ++i) {
      cmd[static_cast<std::size_t>(i)] =
          wh * (1.0 + amp * std::sin(freq * t + 0.7 * i) + step * (i % 2 == 0 ? -1.0 : 1.0));
    }
    for (VehicleSimulator* sim : sims) {
      ASSERT_TRUE(sim->setRotorCommand(cmd));
      sim->step(kDt);
    }
  }
}

VehicleSimulator::Config referenceConfig() {
  VehicleSimulator::Config c = tight(VehicleSimulator::Config{});
  c.method = VehicleSimulator::Method::kBdfNewtonDense;
  c.restart_threshold_rad_s = 0.0;  // CVODE restarted at every command change
  return c;
}

void expectClose(const VehicleSimulator& sim, const VehicleSimulator& ref, double tol_p_m,
                 double tol_w_rad_s, double tol_q_rad) {
  EXPECT_LT((sim.state().p_W - ref.state().p_W).norm(), tol_p_m);
  EXPECT_LT((sim.state().v_W - ref.state().v_W).norm(), 2.0 * tol_p_m);
  EXPECT_LT(sim.state().q_WB.angularDistance(ref.state().q_WB), tol_q_rad);
  EXPECT_LT((sim.state().w_B - ref.state().w_B).norm(), tol_w_rad_s);
  EXPECT_NEAR(sim.energy().energy_used_J, ref.energy().energy_used_J,
              1e-5 * ref.energy().energy_used_J);
}

// Large command changes (above restart_threshold_rad_s) restart CVODE: the
// defaults (Adams) and BDF agree with the tight reference on a tumbling,
// open-loop run (errors grow with the instability; bound ~ 1e-4 relative).
TEST(DynamicsSimulator, RestartedIntegrationMatchesReference) {
  VehicleSimulator ref(referenceConfig());
  VehicleSimulator fast;  // defaults
  VehicleSimulator::Config bdf_cfg;
  bdf_cfg.method = VehicleSimulator::Method::kBdfNewtonDense;
  VehicleSimulator bdf(bdf_cfg);
  runCommanded({&ref, &fast, &bdf}, 0.02, 3.0, true);
  EXPECT_GT(ref.state().w_B.norm(), 0.1);  // it did rotate
  EXPECT_GT((ref.state().p_W - Eigen::Vector3d(0, 0, 10)).norm(), 0.5);  // and move
  expectClose(fast, ref, 5e-4, 5e-5, 1e-4);
  expectClose(bdf, ref, 5e-4, 5e-5, 1e-4);
}

// Small, smooth command changes: the exact default still matches the tight
// reference closely; keeping CVODE's history (threshold = inf) needs far fewer
// internal steps and stays within 0.1 % on the body rate.
TEST(DynamicsSimulator, SmallCommandChangesWithAndWithoutRestart) {
  VehicleSimulator ref(referenceConfig());
  VehicleSimulator exact;  // defaults: restart at every change
  VehicleSimulator::Config keep_cfg;
  keep_cfg.restart_threshold_rad_s = std::numeric_limits<double>::infinity();
  VehicleSimulator keep(keep_cfg);
  // amplitude 0.002 Omega_h at 0.3 rad/s: < 1e-3 rad/s change per 5 ms step
  runCommanded({&ref, &exact, &keep}, 0.002, 0.3, false);
  const double w = ref.state().w_B.norm();
  EXPECT_GT(w, 0.05);
  expectClose(exact, ref, 2e-4, 1e-6, 5e-5);
  EXPECT_LT((keep.state().w_B - ref.state().w_B).norm(), 1e-3 * w);
  EXPECT_LT((keep.state().p_W - ref.state().p_W).norm(), 1e-3);
  EXPECT_LT(2 * keep.stats().steps, exact.stats().steps);
}

TEST(DynamicsSimulator, BadRotorCommandsAreRejectedOrClamped) {
  VehicleSimulator sim;
  const VehicleParams& p = sim.config().vehicle;
  ASSERT_TRUE(sim.setRotorCommand(filled(200.0)));
  auto bad = filled(250.0);
  bad[5] = std::nan("");
  EXPECT_FALSE(sim.setRotorCommand(bad));
  for (double w : sim.rotorCommand()) EXPECT_DOUBLE_EQ(w, 200.0);
  bad[5] = INFINITY;
  EXPECT_FALSE(sim.setRotorCommand(bad));
  EXPECT_DOUBLE_EQ(sim.rotorCommand()[5], 200.0);
  auto wild = filled(1000.0);
  wild[0] = -50.0;
  EXPECT_TRUE(sim.setRotorCommand(wild));
  EXPECT_DOUBLE_EQ(sim.rotorCommand()[0], p.omega_min_rad_s);
  EXPECT_DOUBLE_EQ(sim.rotorCommand()[1], p.omega_max_rad_s);
  run(sim, 0.5);
  for (double w : sim.state().omega_rad_s) EXPECT_TRUE(std::isfinite(w));
  EXPECT_LE(sim.state().omega_rad_s[1], p.omega_max_rad_s);
}

TEST(DynamicsSimulator, BadArgumentsThrow) {
  VehicleSimulator sim;
  EXPECT_THROW(sim.step(0.0), DynamicsError);
  EXPECT_THROW(sim.step(-0.01), DynamicsError);
  EXPECT_THROW(sim.step(std::nan("")), DynamicsError);
  RigidBodyState s;
  s.v_W.x() = std::nan("");
  EXPECT_THROW(sim.reset(s), DynamicsError);
  VehicleSimulator::Config c;
  c.vehicle.mass_kg = -1.0;
  EXPECT_THROW(VehicleSimulator{c}, ParamsError);
}

TEST(DynamicsSimulator, RestsOnSupportWithoutPenetrationOrSliding) {
  VehicleSimulator sim(noDragConfig());
  const VehicleParams& p = sim.config().vehicle;
  sim.setSupportHeight(0.0);
  RigidBodyState s;
  s.p_W = {3.0, -1.0, 2.0};
  s.v_W = {1.0, 0.5, 0.0};
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  sim.reset(s);
  ASSERT_TRUE(sim.setRotorCommand(filled(0.5 * p.hoverOmega_rad_s())));  // thrust = weight / 4
  const double g_eff = 0.75 * p.atmosphere.g_m_s2;
  bool touched = false;
  double x_at_touchdown = 0.0;
  for (int k = 0; k < 600; ++k) {
    sim.step(kDt);
    // rotors spin up from 0, so the fall is slightly faster than g_eff
    ASSERT_GE(sim.state().p_W.z(), 0.0) << "penetration at t=" << sim.time_s();
    if (sim.landed() && !touched) {
      touched = true;
      x_at_touchdown = sim.state().p_W.x();
      EXPECT_LT(sim.time_s(), std::sqrt(2.0 * 2.0 / g_eff) + kDt);
    }
  }
  ASSERT_TRUE(touched);
  EXPECT_TRUE(sim.landed());
  EXPECT_DOUBLE_EQ(sim.state().p_W.z(), 0.0);
  EXPECT_DOUBLE_EQ(sim.state().p_W.x(), x_at_touchdown);  // no sliding
  EXPECT_EQ(sim.state().v_W.norm(), 0.0);
  EXPECT_NEAR(yawOf(sim.state().q_WB), 0.7, 1e-9);  // heading kept
  EXPECT_NEAR(sim.specificForce_B().z(), p.atmosphere.g_m_s2, 1e-12);  // the floor pushes
  EXPECT_GT(sim.energy().energy_used_J, 0.0);  // rotors still spinning cost energy
}

TEST(DynamicsSimulator, StartsLandedAndLiftsOffOnlyAboveWeight) {
  VehicleSimulator sim;
  const VehicleParams& p = sim.config().vehicle;
  sim.setSupportHeight(-4.0);  // tube floor
  RigidBodyState s;
  s.p_W = {0.0, 0.0, -4.0};
  sim.reset(s);
  EXPECT_TRUE(sim.landed());
  ASSERT_TRUE(sim.setRotorCommand(filled(0.99 * p.hoverOmega_rad_s())));
  run(sim, 2.0);
  EXPECT_TRUE(sim.landed());
  EXPECT_DOUBLE_EQ(sim.state().p_W.z(), -4.0);
  ASSERT_TRUE(sim.setRotorCommand(filled(1.1 * p.hoverOmega_rad_s())));
  run(sim, 2.0);
  EXPECT_FALSE(sim.landed());
  EXPECT_GT(sim.state().p_W.z(), -4.0 + 0.5);
  EXPECT_NEAR(sim.state().p_W.x(), 0.0, 1e-9);
  EXPECT_EQ(sim.stats().events, 1);  // one lift-off
  // Back down: rotors at 80% hover speed, it lands again and stays.
  ASSERT_TRUE(sim.setRotorCommand(filled(0.8 * p.hoverOmega_rad_s())));
  run(sim, 5.0);
  EXPECT_TRUE(sim.landed());
  EXPECT_DOUBLE_EQ(sim.state().p_W.z(), -4.0);
}

TEST(DynamicsSimulator, SupportRisingUnderFlyingVehicleLandsIt) {
  VehicleSimulator sim;
  RigidBodyState s;
  s.p_W.z() = 0.3;
  sim.reset(s);
  sim.setSupportHeight(0.5);
  EXPECT_TRUE(sim.landed());
  EXPECT_DOUBLE_EQ(sim.state().p_W.z(), 0.5);
  sim.setSupportHeight(-std::numeric_limits<double>::infinity());
  EXPECT_FALSE(sim.landed());
  run(sim, 0.5);
  EXPECT_LT(sim.state().p_W.z(), 0.5);
}

}  // namespace
}  // namespace mcq::dynamics
