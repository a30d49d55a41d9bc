// The IMU-loss attitude predictor (flight/control/attitude_predictor) against
// the simulator's model (mcq_sim_engine, with its noise models): the
// controller flies the simulated vehicle on the IMU and the fixes, cruising at
// 0.9 m/s along the tube, then turns sideways; the IMU is cut at the first
// step the truth rolls or pitches at more than 0.8 rad/s (the motion of
// scenario.imu-failure at its fault). From then on the controller flies on the
// predicted attitude and rate and the fixes' position and velocity, braking to
// hold where the loss began. Measured: the attitude error (angle of the
// rotation between predicted and true attitude) and the tilt error (angle
// between the predicted and true body z axes) after 0.5, 1, 2, 5 and 30 s,
// with the observer on the fixes' velocity and without it (model only).
// Asserted (observer on, the flight's default): tilt error under 0.02 rad at
// every instant of the 30 s, the vehicle brakes and holds (within 0.5 m of
// the hold point after 5 s, at < 0.1 m/s after 10 s), true tilt < 0.5 rad,
// no collision; model only: tilt error under 0.05 rad for the first 2 s
// (what the flight leans on before the observer has converged).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "control/attitude_predictor.hpp"
#include "control/errors.hpp"
#include "control/flight_controller.hpp"
#include "engine/simulation.hpp"
#include "sim_harness.hpp"

using namespace mcq::control;

namespace {

constexpr int kMarks = 6;
constexpr double kMark_s[kMarks] = {0.5, 1.0, 2.0, 5.0, 10.0, 30.0};

struct LossRun {
  double att_rad[kMarks] = {};   // attitude error at the marks
  double tilt_rad[kMarks] = {};  // tilt error at the marks
  double max_tilt_err_rad = 0.0;
  double max_tilt_err_2s_rad = 0.0, max_tilt_err_10s_rad = 0.0;
  double rate_at_loss_rad_s = 0.0, speed_at_loss_m_s = 0.0;
  double hold_err_5s_m = 0.0, speed_10s_m_s = 0.0, max_true_tilt_rad = 0.0;
  std::uint64_t collisions = 0;
  double flown_s = 0.0;  // without the IMU
};

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.conjugate() * b).angle();
}
double tiltBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double c = (a * Eigen::Vector3d::UnitZ()).dot(b * Eigen::Vector3d::UnitZ());
  return std::acos(std::clamp(c, -1.0, 1.0));
}

// What the simulated vehicle has that the flight's model does not know.
struct Mismatch {
  double inertia_factor = 1.0;  // the true inertia over the model's
  int weak_rotor = 0;           // 1..8: this rotor reaches only weak_factor of its command
  double weak_factor = 1.0;
};

LossRun flyWithImuLoss(std::uint64_t seed, double bandwidth_rad_s, const Mismatch& mismatch = {},
                       double duration_s = 30.0) {
  mcq::sim::SimulationConfig sc;
  sc.scan_period_s = 1e6;  // no scans needed
  sc.estimator.seed = seed + 1;
  sc.imu.seed = seed + 2;
  const VehicleConfig vehicle = testing_support::vehicleFromSim(sc.vehicle.vehicle);
  sc.vehicle.vehicle.inertia_kg_m2 *= mismatch.inertia_factor;
  if (mismatch.weak_rotor > 0) {
    mcq::sim::Fault f;
    f.kind = mcq::sim::FaultKind::RotorDegradation;
    f.at_s = 0.0;
    f.rotor = mismatch.weak_rotor;
    f.speed_factor = mismatch.weak_factor;
    sc.faults = mcq::sim::FaultSchedule({f});
  }
  const auto world = std::make_shared<const mcq::world::World>(
      mcq::world::World::fromYaml(std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml"));
  mcq::sim::Simulation sim(sc, world);
  FlightController fc(makeFlightControllerConfig(vehicle));
  AttitudePredictorConfig pc;
  pc.vehicle = vehicle;
  pc.observer_bandwidth_rad_s = bandwidth_rad_s;
  AttitudePredictor pred(pc);

  const Eigen::Vector3d start = sim.truth().p_W;
  const double t_cruise = 8.0, t_turn = 12.0, speed = 0.9;
  double t_loss = -1.0;
  Eigen::Vector3d hold = Eigen::Vector3d::Zero();
  LossRun r;
  int mark = 0;
  while (true) {
    const double t = sim.time_s();
    const auto& truth = sim.truth();
    if (t_loss < 0 && t >= t_turn &&
        (std::abs(truth.w_B.x()) > 0.8 || std::abs(truth.w_B.y()) > 0.8 || t >= t_turn + 2.0)) {
      t_loss = t;
      hold = sim.estimate().p_W;
      r.rate_at_loss_rad_s = truth.w_B.head<2>().norm();
      r.speed_at_loss_m_s = truth.v_W.norm();
    }
    const bool lost = t_loss >= 0;
    if (!lost) pred.onImu({t, sim.imu().q_WB, sim.imu().w_B, sim.imu().f_B});
    pred.onFix({t, sim.estimate().p_W, sim.estimate().v_W});
    const AttitudePrediction a = pred.predict(t);
    if (lost) {
      const double since = t - t_loss;
      const double tilt_err = tiltBetween(a.q_WB, truth.q_WB);
      r.max_tilt_err_rad = std::max(r.max_tilt_err_rad, tilt_err);
      if (since <= 2.0) r.max_tilt_err_2s_rad = std::max(r.max_tilt_err_2s_rad, tilt_err);
      if (since <= 10.0) r.max_tilt_err_10s_rad = std::max(r.max_tilt_err_10s_rad, tilt_err);
      const Eigen::Vector3d e = eulerFromQuaternion(truth.q_WB);
      r.max_true_tilt_rad = std::max({r.max_true_tilt_rad, std::abs(e.x()), std::abs(e.y())});
      if (mark < kMarks && since >= kMark_s[mark] - 1e-9) {
        r.att_rad[mark] = angleBetween(a.q_WB, truth.q_WB);
        r.tilt_rad[mark] = tilt_err;
        if (kMark_s[mark] == 5.0) r.hold_err_5s_m = (truth.p_W - hold).norm();
        if (kMark_s[mark] == 10.0) r.speed_10s_m_s = truth.v_W.norm();
        ++mark;
      }
      if (mark == kMarks || since >= duration_s) break;
    }
    FlightController::Input in;
    in.t_s = t;
    in.p_W = sim.estimate().p_W;
    in.v_W = sim.estimate().v_W;
    in.q_WB = lost ? a.q_WB : sim.imu().q_WB;
    in.w_B = lost ? a.w_B : sim.imu().w_B;
    // Take off to 1.5 m, cruise along the tube, turn sideways; hold once the IMU is lost.
    if (lost) {
      in.p_ref_W = hold;
    } else if (t < t_cruise) {
      in.p_ref_W = start + Eigen::Vector3d(0.0, 0.0, 1.5);
    } else if (t < t_turn) {
      in.p_ref_W = start + Eigen::Vector3d(speed * (t - t_cruise), 0.0, 1.5);
      in.v_ref_W = Eigen::Vector3d(speed, 0.0, 0.0);
    } else {
      in.p_ref_W = start + Eigen::Vector3d(speed * (t_turn - t_cruise), 1.5, 1.5);
    }
    const auto cmd = fc.update(in);
    pred.onCommand(t, cmd);
    sim.applyCommand(cmd);
    sim.advance();
  }
  r.collisions = sim.collisions();
  r.flown_s = t_loss >= 0 ? sim.time_s() - t_loss : 0.0;
  return r;
}

void print(const char* what, std::uint64_t seed, const LossRun& r) {
  std::printf("%s seed %lu: at the loss %.2f rad/s, %.2f m/s; attitude error at 0.5/1/2/5/10/30 s: "
              "%.4f %.4f %.4f %.4f %.4f %.4f rad; tilt error %.4f %.4f %.4f %.4f %.4f %.4f rad (max %.4f, "
              "max in 2 s %.4f, in 10 s %.4f); hold error at 5 s %.3f m, speed at 10 s %.3f m/s, true tilt max %.3f rad, %lu collisions in %.1f s\n",
              what, static_cast<unsigned long>(seed), r.rate_at_loss_rad_s, r.speed_at_loss_m_s, r.att_rad[0],
              r.att_rad[1], r.att_rad[2], r.att_rad[3], r.att_rad[4], r.att_rad[5], r.tilt_rad[0], r.tilt_rad[1],
              r.tilt_rad[2], r.tilt_rad[3], r.tilt_rad[4], r.tilt_rad[5], r.max_tilt_err_rad, r.max_tilt_err_2s_rad, r.max_tilt_err_10s_rad,
              r.hold_err_5s_m, r.speed_10s_m_s, r.max_true_tilt_rad, static_cast<unsigned long>(r.collisions),
              r.flown_s);
}

}  // namespace

TEST(AttitudePredictorSim, ObserverKeepsTheTiltFromARollingStart) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const LossRun r = flyWithImuLoss(seed, AttitudePredictorConfig{}.observer_bandwidth_rad_s);
    print("observer", seed, r);
    EXPECT_GT(r.rate_at_loss_rad_s, 0.8) << "seed " << seed << ": the loss starts rolling";
    EXPECT_GT(r.speed_at_loss_m_s, 0.5) << "seed " << seed << ": and cruising";
    EXPECT_LT(r.max_tilt_err_rad, 0.02) << "seed " << seed;
    EXPECT_LT(r.hold_err_5s_m, 0.5) << "seed " << seed << ": brakes to the hold point";
    EXPECT_LT(r.speed_10s_m_s, 0.1) << "seed " << seed << ": and holds";
    EXPECT_LT(r.max_true_tilt_rad, 0.5) << "seed " << seed;
    EXPECT_EQ(r.collisions, 0u) << "seed " << seed;
  }
}

TEST(AttitudePredictorSim, ModelAloneHoldsForTheFirstSeconds) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const LossRun r = flyWithImuLoss(seed, 0.0);
    print("model only", seed, r);
    EXPECT_LT(r.max_tilt_err_2s_rad, 0.05) << "seed " << seed;
  }
}

// The model is the simulator's own above, so those runs show the noise of the
// last IMU sample, not model error. Here the true vehicle differs from the
// model: 15 % more inertia, or rotor 1 at 97 % of its command for the whole
// flight (a constant torque the model does not have: the bias d_B learnt while
// the IMU worked stands for it). Flown 10 s without the IMU (the failsafe's
// 5 s hold and the start of the landing); printed for 30 s, where these cases
// are no longer bounded (docs/control.md).
TEST(AttitudePredictorSim, ObserverWithAModelError) {
  Mismatch inertia;
  inertia.inertia_factor = 1.15;
  Mismatch rotor;
  rotor.weak_rotor = 1;
  rotor.weak_factor = 0.97;
  for (const auto& [name, m] : {std::pair{"inertia +15 %", inertia}, std::pair{"rotor 1 at 97 %", rotor}}) {
    const LossRun r = flyWithImuLoss(1, AttitudePredictorConfig{}.observer_bandwidth_rad_s, m, 10.0);
    print(name, 1, r);
    print((std::string(name) + ", 30 s").c_str(), 1,
          flyWithImuLoss(1, AttitudePredictorConfig{}.observer_bandwidth_rad_s, m));
    EXPECT_LT(r.max_tilt_err_10s_rad, 0.2) << name;
    EXPECT_LT(r.hold_err_5s_m, 0.5) << name;
    EXPECT_LT(r.speed_10s_m_s, 0.15) << name;
    EXPECT_EQ(r.collisions, 0u) << name;
  }
}

TEST(AttitudePredictor, BadInputAndConfigurationAreNamed) {
  AttitudePredictorConfig c;
  c.vehicle.motor_tau_s = 0.0;
  try {
    AttitudePredictor p(c);
    FAIL() << "a zero motor time constant was accepted";
  } catch (const ControlConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("motor_tau_s"), std::string::npos) << e.what();
  }
  c = {};
  c.observer_bandwidth_rad_s = -1.0;
  EXPECT_THROW(AttitudePredictor{c}, ControlConfigError);
  AttitudePredictor p;
  ImuReading imu;
  imu.w_B.x() = std::nan("");
  try {
    p.onImu(imu);
    FAIL() << "a NaN rate was accepted";
  } catch (const ControlInputError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.w_B"), std::string::npos) << e.what();
  }
  std::array<double, 8> cmd{};
  cmd[3] = INFINITY;
  EXPECT_THROW(p.onCommand(0.0, cmd), ControlInputError);
  EXPECT_FALSE(p.valid());
}
