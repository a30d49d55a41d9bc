// Dead reckoning against the simulator's model (mcq_sim_engine): the
// controller flies the simulated vehicle on the navigator's state, with the
// simulator's noise models (estimator, AHRS, accelerometer bias and noise);
// the navigation fixes stop for 5 s while the vehicle flies a 2 m step. The
// drift of the dead-reckoned position and velocity from the truth after 1 to
// 5 s is bounded by what the noise model allows, for several seeds:
//   position, per axis: sqrt((b t^2 / 2)^2 + (s_v t)^2 + s_p^2)
//     with the accelerometer bias b (1-sigma 0.01 m/s^2), the last fix's
//     velocity and position noise s_v = 0.01 m/s, s_p = 0.02 m:
//     0.023 m at 1 s, 0.136 m at 5 s (1 sigma per axis);
//   velocity, per axis: sqrt((b t)^2 + s_v^2): 0.014 m/s at 1 s, 0.051 m/s at 5 s.
// Asserted: the 3-D position error under 0.1 m at 1 s and 0.6 m at 5 s, the
// velocity error under 0.06 / 0.25 m/s (4-5 sigma of the norm), and the
// vehicle keeps flying the step (the attitude loop runs on the IMU).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "control/flight_controller.hpp"
#include "control/inertial_navigator.hpp"
#include "engine/simulation.hpp"
#include "sim_harness.hpp"

using namespace mcq::control;

namespace {

struct Drift {
  double p_m[6] = {0, 0, 0, 0, 0, 0};    // |p_nav - p_true| at 0..5 s into the loss
  double v_m_s[6] = {0, 0, 0, 0, 0, 0};
  double final_x_m = 0.0;                 // true x at the end of the loss
  double max_tilt_rad = 0.0;
};

Drift flyWithALoss(std::uint64_t seed) {
  mcq::sim::SimulationConfig sc;
  sc.scan_period_s = 1e6;  // no scans needed: one at step 0
  sc.estimator.seed = seed + 1;
  sc.imu.seed = seed + 2;
  const auto world = std::make_shared<const mcq::world::World>(
      mcq::world::World::fromYaml(std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml"));
  mcq::sim::Simulation sim(sc, world);
  FlightController fc(makeFlightControllerConfig(testing_support::vehicleFromSim(sc.vehicle.vehicle)));
  InertialNavigatorConfig nc;
  nc.gravity_m_s2 = sc.vehicle.vehicle.atmosphere.g_m_s2;
  InertialNavigator nav(nc);

  const Eigen::Vector3d start = sim.truth().p_W;
  const double t_loss = 8.0, t_end = 13.0;
  Drift d;
  int sample = 0;
  while (sim.time_s() < t_end + 1e-9) {
    const double t = sim.time_s();
    const auto& m = sim.imu();
    nav.onImu({t, m.q_WB, m.w_B, m.f_B});
    if (t < t_loss) nav.onFix({t, sim.estimate().p_W, sim.estimate().v_W});
    const NavigationState s = nav.state();
    if (t >= t_loss - 1e-9 && sample <= 5 && t >= t_loss + sample - 1e-9) {
      d.p_m[sample] = (s.p_W - sim.truth().p_W).norm();
      d.v_m_s[sample] = (s.v_W - sim.truth().v_W).norm();
      ++sample;
    }
    if (t >= t_loss) {
      const Eigen::Vector3d e = eulerFromQuaternion(sim.truth().q_WB);
      d.max_tilt_rad = std::max({d.max_tilt_rad, std::abs(e.x()), std::abs(e.y())});
    }
    FlightController::Input in;
    in.t_s = t;
    in.p_W = s.p_W;
    in.v_W = s.v_W;
    in.q_WB = s.q_WB;
    in.w_B = s.w_B;
    // Take off to 1.5 m, then a 2 m step along the tube when the fixes stop.
    in.p_ref_W = start + Eigen::Vector3d(t >= t_loss ? 2.0 : 0.0, 0.0, 1.5);
    in.yaw_ref_rad = 0.0;
    sim.applyCommand(fc.update(in));
    sim.advance();
  }
  d.final_x_m = sim.truth().p_W.x() - start.x();
  EXPECT_EQ(sim.collisions(), 0u);
  return d;
}

}  // namespace

TEST(InertialNavigatorSim, DriftOverFiveSecondsIsWithinTheNoiseModel) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Drift d = flyWithALoss(seed);
    std::printf("seed %lu: position drift at 1..5 s: %.3f %.3f %.3f %.3f %.3f m; velocity %.3f %.3f %.3f %.3f %.3f m/s\n",
                static_cast<unsigned long>(seed), d.p_m[1], d.p_m[2], d.p_m[3], d.p_m[4], d.p_m[5], d.v_m_s[1],
                d.v_m_s[2], d.v_m_s[3], d.v_m_s[4], d.v_m_s[5]);
    EXPECT_LT(d.p_m[0], 0.1) << "seed " << seed << ": the last fix itself (its noise, 0.02 m per axis)";
    EXPECT_LT(d.p_m[1], 0.1) << "seed " << seed;
    EXPECT_LT(d.p_m[5], 0.6) << "seed " << seed;
    EXPECT_LT(d.v_m_s[1], 0.06) << "seed " << seed;
    EXPECT_LT(d.v_m_s[5], 0.25) << "seed " << seed;
    EXPECT_NEAR(d.final_x_m, 2.0, 0.6) << "seed " << seed << ": the step is flown on dead reckoning";
    EXPECT_LT(d.max_tilt_rad, 0.35) << "seed " << seed << ": the attitude loop holds";
  }
}
