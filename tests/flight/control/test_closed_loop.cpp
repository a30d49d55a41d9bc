// Closed loop without DDS: FlightController (NMPC + attitude + mixer) flying the
// simulator's dynamics (mcq_dynamics) at 200 Hz. Stated errors are asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "control/flight_controller.hpp"
#include "control/potential_field.hpp"
#include "sim_harness.hpp"

using namespace mcq::control;
using namespace mcq::control::testing_support;
using mcq::dynamics::VehicleSimulator;

namespace {

struct Reference {
  Eigen::Vector3d p, v = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

struct Stats {
  double max_rate_violation_rad = 0.0;  // applied |du| - du_max, should be <= 0
  double max_tilt_cmd_rad = 0.0;
  double max_speed_m_s = 0.0;
  double min_omega = 1e9, max_omega = 0.0;
  double min_thrust = 1e9, max_thrust = 0.0;
  long solves = 0;
};

class Flight {
 public:
  explicit Flight(const Eigen::Vector3d& p0, double max_speed = 1.0, bool ground = false,
                  double sim_mass_factor = 1.0,
                  const std::function<void(FlightControllerConfig&)>& tweak = {})
      : sc_(makeSimConfig(sim_mass_factor)), sim_(sc_) {
    sim_.reset(hoverState(p0, sc_.vehicle));
    if (ground) {
      sim_.setSupportHeight(0.0);
      auto s = sim_.state();
      s.omega_rad_s.fill(0.0);
      sim_.reset(s);
      sim_.setSupportHeight(0.0);
    }
    // The controller keeps the nominal numbers even when the simulated vehicle differs.
    FlightControllerConfig cfg = makeFlightControllerConfig(
        vehicleFromSim(mcq::dynamics::VehicleParams::marsBaseline()));
    cfg.max_speed_m_s = max_speed;
    if (tweak) tweak(cfg);
    fc_ = std::make_unique<FlightController>(cfg);
    prev_u_ = NmpcInput(cfg.vehicle.gravity_m_s2, 0, 0);
  }

  // Flies for duration_s; per_step sees (t, state) after each 5 ms step.
  void fly(double duration_s, const std::function<Reference(double)>& ref,
           const std::function<void(double, const mcq::dynamics::RigidBodyState&)>& per_step = {}) {
    const int steps = static_cast<int>(std::lround(duration_s / dt_));
    const NmpcBounds& b = fc_->config().nmpc.bounds;
    for (int i = 0; i < steps; ++i) {
      const auto& s = sim_.state();
      const Reference r = ref(t_);
      FlightController::Input in;
      in.t_s = t_;
      in.p_W = s.p_W;
      in.v_W = s.v_W;
      in.q_WB = s.q_WB;
      in.w_B = s.w_B;
      in.p_ref_W = r.p;
      in.v_ref_W = r.v;
      in.yaw_ref_rad = r.yaw;
      const std::array<double, 8> cmd = fc_->update(in);
      if (fc_->nmpcStatistics().solves != stats.solves) {
        stats.solves = fc_->nmpcStatistics().solves;
        const NmpcInput u = fc_->lastNmpcResult().u0;
        stats.max_rate_violation_rad = std::max(
            {stats.max_rate_violation_rad, std::abs(u(1) - prev_u_(1)) - b.droll_max_rad,
             std::abs(u(2) - prev_u_(2)) - b.dpitch_max_rad});
        stats.max_tilt_cmd_rad = std::max({stats.max_tilt_cmd_rad, std::abs(u(1)), std::abs(u(2))});
        stats.min_thrust = std::min(stats.min_thrust, u(0));
        stats.max_thrust = std::max(stats.max_thrust, u(0));
        prev_u_ = u;
      }
      for (double om : cmd) {
        stats.min_omega = std::min(stats.min_omega, om);
        stats.max_omega = std::max(stats.max_omega, om);
      }
      sim_.setRotorCommand(cmd);
      sim_.step(dt_);
      t_ += dt_;
      stats.max_speed_m_s = std::max(stats.max_speed_m_s, sim_.state().v_W.norm());
      if (per_step) per_step(t_, sim_.state());
    }
  }

  void expectConstraintsHeld() const {
    const NmpcBounds& b = fc_->config().nmpc.bounds;
    EXPECT_LE(stats.max_rate_violation_rad, 1e-12);
    EXPECT_LE(stats.max_tilt_cmd_rad, std::max(b.roll_max_rad, b.pitch_max_rad) + 1e-12);
    EXPECT_GE(stats.min_thrust, b.thrust_min_m_s2 - 1e-12);
    EXPECT_LE(stats.max_thrust, b.thrust_max_m_s2 + 1e-12);
    EXPECT_GE(stats.min_omega, sc_.vehicle.omega_min_rad_s);
    EXPECT_LE(stats.max_omega, sc_.vehicle.omega_max_rad_s);
  }

  const mcq::dynamics::RigidBodyState& state() const { return sim_.state(); }
  VehicleSimulator& sim() { return sim_; }
  FlightController& controller() { return *fc_; }
  double t() const { return t_; }
  Stats stats;

 private:
  static VehicleSimulator::Config makeSimConfig(double mass_factor) {
    VehicleSimulator::Config c;
    c.vehicle.mass_kg *= mass_factor;
    return c;
  }
  VehicleSimulator::Config sc_;
  VehicleSimulator sim_;
  std::unique_ptr<FlightController> fc_;
  NmpcInput prev_u_;
  double t_ = 0.0;
  const double dt_ = 0.005;
};

}  // namespace

TEST(ControlClosedLoop, VehicleCopiesAgree) {
  // The flight stack's VehicleConfig defaults equal the simulator's baseline.
  const VehicleConfig mine;
  const VehicleConfig sim = vehicleFromSim(mcq::dynamics::VehicleParams::marsBaseline());
  EXPECT_DOUBLE_EQ(mine.mass_kg, sim.mass_kg);
  EXPECT_DOUBLE_EQ(mine.arm_length_m, sim.arm_length_m);
  EXPECT_NEAR(mine.thrust_coeff_N_s2, sim.thrust_coeff_N_s2, 1e-9);
  EXPECT_NEAR(mine.drag_torque_coeff_Nm_s2, sim.drag_torque_coeff_Nm_s2, 1e-9);
  EXPECT_TRUE(mine.inertia_kg_m2.isApprox(sim.inertia_kg_m2));
  EXPECT_DOUBLE_EQ(mine.omega_max_rad_s, sim.omega_max_rad_s);
  EXPECT_DOUBLE_EQ(mine.gravity_m_s2, sim.gravity_m_s2);
  EXPECT_DOUBLE_EQ(mine.motor_tau_s, sim.motor_tau_s);
  EXPECT_DOUBLE_EQ(mine.rotor_inertia_kg_m2, sim.rotor_inertia_kg_m2);
}

TEST(ControlClosedLoop, TakeOffToTwoMetresAndHover) {
  // Stated errors: within 0.10 m of (0,0,2) 10 s after take-off; during the following
  // 5 s of hover the error stays below 0.05 m.
  Flight f(Eigen::Vector3d::Zero(), 1.0, /*ground=*/true);
  const Reference hover{Eigen::Vector3d(0, 0, 2)};
  f.fly(10.0, [&](double) { return hover; });
  EXPECT_LT((f.state().p_W - hover.p).norm(), 0.10);
  double max_err = 0.0;
  f.fly(5.0, [&](double) { return hover; }, [&](double, const auto& s) {
    max_err = std::max(max_err, (s.p_W - hover.p).norm());
  });
  std::printf("hover max error %.4f m, max speed %.3f m/s\n", max_err, f.stats.max_speed_m_s);
  EXPECT_LT(max_err, 0.05);
  EXPECT_LT(f.stats.max_speed_m_s, 1.05);  // speed limit 1 m/s (speed profile)
  EXPECT_FALSE(f.sim().landed());
  f.expectConstraintsHeld();
  EXPECT_EQ(f.controller().nmpcStatistics().solves, 300);  // 20 Hz over 15 s
}

TEST(ControlClosedLoop, FiveMetreStep) {
  // Stated errors: overshoot along x < 0.25 m, lateral/vertical deviation < 0.15 m,
  // within 0.10 m of the target 12 s after the step; speed limit 1 m/s respected
  // within 15 %.
  Flight f(Eigen::Vector3d(0, 0, 2), 1.0);
  const Reference target{Eigen::Vector3d(5, 0, 2)};
  double max_x = 0.0, max_dev = 0.0;
  f.fly(12.0, [&](double) { return target; }, [&](double, const auto& s) {
    max_x = std::max(max_x, s.p_W.x());
    max_dev = std::max(max_dev, std::hypot(s.p_W.y(), s.p_W.z() - 2.0));
  });
  const double final_err = (f.state().p_W - target.p).norm();
  std::printf("step: overshoot %.3f m, deviation %.3f m, final error %.3f m, max speed %.3f m/s\n",
              max_x - 5.0, max_dev, final_err, f.stats.max_speed_m_s);
  EXPECT_LT(max_x - 5.0, 0.25);
  EXPECT_LT(max_dev, 0.15);
  EXPECT_LT(final_err, 0.10);
  EXPECT_LT(f.stats.max_speed_m_s, 1.15);
  f.expectConstraintsHeld();
}

TEST(ControlClosedLoop, FigureEightTracked) {
  // Lemniscate x = 3 sin(wt), y = 1.5 sin(2wt) at 2 m, period 30 s (peak speed ~0.9 m/s),
  // reference velocity fed forward, yaw following the path direction.
  // Stated errors after a 5 s lead-in: RMS position error < 0.12 m, max < 0.20 m.
  Flight f(Eigen::Vector3d(0, 0, 2), 1.5);
  const double w = 2.0 * M_PI / 30.0;
  auto ref = [&](double t) {
    Reference r;
    r.p = Eigen::Vector3d(3 * std::sin(w * t), 1.5 * std::sin(2 * w * t), 2.0);
    r.v = Eigen::Vector3d(3 * w * std::cos(w * t), 3 * w * std::cos(2 * w * t), 0.0);
    r.yaw = std::atan2(r.v.y(), r.v.x());
    return r;
  };
  double sum_sq = 0.0, max_err = 0.0;
  long n = 0;
  f.fly(35.0, ref, [&](double t, const auto& s) {
    if (t < 5.0) return;
    const double e = (s.p_W - ref(t).p).norm();
    sum_sq += e * e;
    max_err = std::max(max_err, e);
    ++n;
  });
  const double rms = std::sqrt(sum_sq / static_cast<double>(n));
  std::printf("figure eight: RMS %.3f m, max %.3f m, time-capped %ld, not converged %ld of %ld\n",
              rms, max_err, f.controller().nmpcStatistics().time_capped,
              f.controller().nmpcStatistics().not_converged, f.stats.solves);
  EXPECT_LT(rms, 0.12);
  EXPECT_LT(max_err, 0.20);
  f.expectConstraintsHeld();
}

TEST(ControlClosedLoop, Landing) {
  // Descend from 2 m with the reference moving down at 0.3 m/s to 0.3 m below the
  // floor: stated result: touchdown within 12 s at < 0.5 m/s vertical speed, within
  // 0.15 m of the point below the start.
  Flight f(Eigen::Vector3d(0, 0, 2), 1.0);
  f.sim().setSupportHeight(0.0);
  auto ref = [](double t) {
    Reference r;
    r.p = Eigen::Vector3d(0, 0, std::max(-0.3, 2.0 - 0.3 * t));
    r.v = Eigen::Vector3d(0, 0, r.p.z() > -0.3 ? -0.3 : 0.0);
    return r;
  };
  double vz_at_contact = 0.0, t_contact = -1.0;
  double vz_prev = 0.0;
  f.fly(12.0, ref, [&](double t, const auto& s) {
    if (t_contact < 0.0 && f.sim().landed()) {
      t_contact = t;
      vz_at_contact = vz_prev;
    }
    vz_prev = s.v_W.z();
  });
  std::printf("landing: touchdown at %.2f s, vz %.3f m/s, xy %.3f m\n", t_contact,
              vz_at_contact, f.state().p_W.head<2>().norm());
  ASSERT_GT(t_contact, 0.0);
  EXPECT_TRUE(f.sim().landed());
  EXPECT_GT(vz_at_contact, -0.5);
  EXPECT_LT(f.state().p_W.head<2>().norm(), 0.15);
  f.expectConstraintsHeld();
}

TEST(ControlClosedLoop, HeavierVehicleOffsetRemovedByPositionIntegral) {
  // Model mismatch: the simulated vehicle is 10 % heavier than the controller thinks.
  // The NMPC alone has no integral action and settles below the reference (stated:
  // 0.05..0.25 m); with the flight controller's gated position integral (default) the
  // offset after 15 s is < 0.02 m. No constraint violation either way.
  const Reference hover{Eigen::Vector3d(0, 0, 2)};
  Flight plain(Eigen::Vector3d(0, 0, 2), 1.0, false, 1.10,
               [](FlightControllerConfig& c) { c.position_integral_gain_1_s = 0.0; });
  plain.fly(15.0, [&](double) { return hover; });
  const Eigen::Vector3d e0 = plain.state().p_W - hover.p;
  Flight integ(Eigen::Vector3d(0, 0, 2), 1.0, false, 1.10);
  integ.fly(15.0, [&](double) { return hover; });
  const Eigen::Vector3d e1 = integ.state().p_W - hover.p;
  std::printf("10 %% heavier: z error without integral %.3f m, with %.4f m (offset %.3f m)\n",
              e0.z(), e1.z(), integ.controller().integralOffset().z());
  EXPECT_LT(e0.z(), -0.05);
  EXPECT_GT(e0.z(), -0.25);
  EXPECT_LT(e1.norm(), 0.02);
  EXPECT_LT(e0.head<2>().norm(), 0.05);
  plain.expectConstraintsHeld();
  integ.expectConstraintsHeld();
}

TEST(ControlClosedLoop, PotentialFieldKeepsVehicleOffAWall) {
  // Goal 4 m behind a wall (plane x = 4 m, 8 m x 8 m, 0.2 m point pitch): the APF in front
  // of the controller (as the process layer wires it, 20 Hz) must stop the vehicle short of
  // the wall. Stated: the centre stays >= 1.0 m (the bounding-sphere radius) from the
  // wall, and the vehicle comes to rest (speed < 0.1 m/s) within 20 s.
  Flight f(Eigen::Vector3d(0, 0, 2), 1.0);
  std::vector<Eigen::Vector3d> wall;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) wall.emplace_back(4.0, 0.2 * i, 2.0 + 0.2 * j);
  PotentialField apf;
  const Eigen::Vector3d goal(8, 0, 2);
  Reference ref{Eigen::Vector3d(0, 0, 2)};
  std::vector<Eigen::Vector3f> rel;
  double next_apf = 0.0, max_x = 0.0;
  f.fly(20.0, [&](double t) {
    if (t + 1e-9 >= next_apf) {
      next_apf += 0.05;
      rel.clear();
      const Eigen::Vector3d p = f.state().p_W;
      for (const auto& w : wall) {
        if ((w - p).norm() < 10.0) rel.push_back((w - p).cast<float>());  // lidar range
      }
      ref.p = apf.update(p, goal, rel, 0.05).p_ref_W;
    }
    return ref;
  }, [&](double, const auto& s) { max_x = std::max(max_x, s.p_W.x()); });
  std::printf("APF wall: closest approach %.3f m, final speed %.3f m/s at (%.2f %.2f %.2f)\n",
              4.0 - max_x, f.state().v_W.norm(), f.state().p_W.x(), f.state().p_W.y(),
              f.state().p_W.z());
  EXPECT_GE(4.0 - max_x, 1.0);
  EXPECT_LT(f.state().v_W.norm(), 0.1);
  EXPECT_GT(max_x, 1.0);  // it did move toward the goal
  f.expectConstraintsHeld();
}
