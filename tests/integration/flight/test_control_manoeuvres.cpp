// The control chain closed through the simulator over real DDS:
// mcq_flight flies mcq_sim in lockstep through a trajectory plan (a control
// test manoeuvre, docs/mission.md): take-off, hover, a 4 m step, a
// figure-eight, then home and landing. Every error and constraint is taken
// from the flight stack's own record (flight_log.csv, 10 Hz, with the
// extremes of the applied NMPC input between rows); the stated errors are in
// docs/control.md ("Closed loop over DDS").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <Eigen/Core>

#include "control/nmpc_problem.hpp"
#include "flight_log_reader.hpp"
#include "mission_harness.hpp"

namespace {

using mcq::testing::MissionRunOptions;

constexpr double kPi = 3.14159265358979323846;
// The manoeuvre, in s of trajectory time and m from the hover point.
constexpr double kHoverEnd = 10.0;      // hover 0..10 s (error counted after 5 s)
constexpr double kStepEnd = 25.0;       // step to (4, 0, 0) at 10 s, held to 25 s
constexpr double kEightStart = 25.0;    // lemniscate 25..55 s around the step's end point
constexpr double kEightPeriod = 30.0;
constexpr double kEightLeadIn = 5.0;    // errors counted after this (the velocity starts at once)
constexpr double kEnd = 60.0;           // held at the centre until 60 s
const Eigen::Vector3d kStep(4.0, 0.0, 0.0);

Eigen::Vector3d eight(double tau) {
  // x = 3 sin(w tau), y = 1.5 sin(2 w tau): the library test's lemniscate
  // (docs/control.md), peak speed 0.89 m/s.
  const double w = 2.0 * kPi / kEightPeriod;
  return kStep + Eigen::Vector3d(3.0 * std::sin(w * tau), 1.5 * std::sin(2.0 * w * tau), 0.0);
}

mcq::mission::MissionPlan manoeuvrePlan() {
  mcq::mission::MissionPlan p;
  p.plan_id = "control-test";
  p.time_budget_s = 120.0;
  p.max_speed_m_s = 1.0;
  // The straight tube's axis (radius 3 m) is about 2.7 m above the landed vehicle.
  p.takeoff_height_m = 2.5;
  auto& tr = p.trajectory;
  tr.push_back({0.0, Eigen::Vector3d::Zero()});
  tr.push_back({kHoverEnd, Eigen::Vector3d::Zero()});
  tr.push_back({kHoverEnd, kStep});  // same time: a step
  tr.push_back({kStepEnd, kStep});
  for (int i = 1; i <= 120; ++i) {  // every 0.25 s: chord error < 3 mm
    const double tau = kEightPeriod * i / 120.0;
    tr.push_back({kEightStart + tau, eight(tau)});
  }
  tr.push_back({kEnd, kStep});
  return p;
}

TEST(ControlOverDds, TakeOffHoverStepFigureEightLanding) {
  MissionRunOptions o;
  o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml";
  o.plan = manoeuvrePlan();
  o.sim_duration_s = 200.0;
  o.wall_limit = std::chrono::seconds(500);
  o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/control-manoeuvres";
  std::filesystem::remove_all(o.run_dir);
  const auto r = mcq::testing::runMission(o);
  ASSERT_TRUE(r.plan_accepted) << r.plan_reason;
  ASSERT_TRUE(r.start_accepted) << r.start_reason;
  EXPECT_TRUE(r.landed) << ::testing::PrintToString(r.phases);
  EXPECT_EQ(r.collisions(), 0u);
  for (const char* ph : {"takeoff", "explore", "homing", "landing", "landed"})
    EXPECT_NE(std::find(r.phases.begin(), r.phases.end(), ph), r.phases.end()) << ph;
  EXPECT_EQ(std::find(r.phases.begin(), r.phases.end(), "failsafe"), r.phases.end());
  EXPECT_EQ(r.flight_exit, 0);

  const auto log = mcq::testing::readFlightLog(o.run_dir + "/flight/flight_log.csv");
  ASSERT_GT(log.rows.size(), 600u);
  const mcq::control::NmpcBounds bounds;  // what the flight stack flies with (defaults)

  double hover_max = 0.0, step_over = -1e9, step_cross = 0.0, step_settle_tau = kHoverEnd;
  double e8_sum2 = 0.0, e8_max = 0.0, tau_max = -1.0;
  int e8_n = 0, hover_n = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Constant(NAN);
  double thrust_min = 1e9, thrust_max = -1e9, tilt_max = 0.0, tilt_step_max = 0.0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const std::string& ph = log.text(i, "phase");
    if (ph == "idle" || ph == "landed") continue;
    // The constraints hold over the whole flight (take-off and landing included).
    thrust_min = std::min(thrust_min, log.num(i, "thrust_min_m_s2"));
    thrust_max = std::max(thrust_max, log.num(i, "thrust_max_m_s2"));
    tilt_max = std::max(tilt_max, log.num(i, "tilt_ref_max_rad"));
    tilt_step_max = std::max(tilt_step_max, log.num(i, "tilt_ref_step_max_rad"));
    const double tau = log.num(i, "trajectory_time_s");
    if (tau < 0.0) continue;
    tau_max = std::max(tau_max, tau);
    const Eigen::Vector3d p(log.num(i, "x_m"), log.num(i, "y_m"), log.num(i, "z_m"));
    const Eigen::Vector3d ref(log.num(i, "ref_x_m"), log.num(i, "ref_y_m"), log.num(i, "ref_z_m"));
    if (tau < kHoverEnd) {
      origin = ref;  // the hover point (the reference there)
      if (tau >= 5.0) {
        hover_max = std::max(hover_max, (p - ref).norm());
        ++hover_n;
      }
    } else if (tau < kStepEnd) {
      const Eigen::Vector3d target = origin + kStep;
      const Eigen::Vector3d e = p - target;
      step_over = std::max(step_over, e.x());  // beyond the target along the step
      step_cross = std::max(step_cross, std::hypot(e.y(), e.z()));
      if (e.norm() > 0.10) step_settle_tau = tau;
    } else if (tau >= kEightStart + kEightLeadIn && tau <= kEightStart + kEightPeriod) {
      const double e = (p - ref).norm();
      e8_sum2 += e * e;
      e8_max = std::max(e8_max, e);
      ++e8_n;
    }
  }
  const double e8_rms = e8_n > 0 ? std::sqrt(e8_sum2 / e8_n) : NAN;
  std::printf("over DDS: hover max %.3f m (%d rows); step overshoot %.3f m, cross-track max %.3f m, "
              "settled within 0.10 m %.1f s after the step; figure-eight RMS %.3f m, max %.3f m (%d rows); "
              "thrust %.3f..%.3f m/s^2, tilt ref max %.4f rad, per-step change max %.4f rad; wall %.0f s\n",
              hover_max, hover_n, step_over, step_cross, step_settle_tau - kHoverEnd, e8_rms, e8_max, e8_n,
              thrust_min, thrust_max, tilt_max, tilt_step_max, r.wall_s);
  ASSERT_GE(tau_max, kEnd - 0.5) << "the trajectory was not flown to its end";
  ASSERT_GT(hover_n, 40);
  ASSERT_GT(e8_n, 200);
  // Stated errors (docs/control.md). The estimate the flight stack flies on
  // has 2 cm of noise per axis (simulator default), which is in these numbers.
  EXPECT_LT(hover_max, 0.15);
  EXPECT_LT(step_over, 0.25);
  EXPECT_LT(step_cross, 0.20);
  EXPECT_LT(step_settle_tau - kHoverEnd, 12.0);
  EXPECT_LT(e8_rms, 0.15);
  EXPECT_LT(e8_max, 0.30);
  // Constraints: thrust and tilt bounds and Eq. 5 per NMPC step, never violated.
  constexpr double kTol = 1e-9;
  EXPECT_GE(thrust_min, bounds.thrust_min_m_s2 - kTol);
  EXPECT_LE(thrust_max, bounds.thrust_max_m_s2 + kTol);
  EXPECT_LE(tilt_max, std::max(bounds.roll_max_rad, bounds.pitch_max_rad) + kTol);
  EXPECT_LE(tilt_step_max, std::max(bounds.droll_max_rad, bounds.dpitch_max_rad) + kTol);
  // Landed back near home.
  EXPECT_LT(r.status.back().distance_from_base_m, 1.0);
}

}  // namespace
