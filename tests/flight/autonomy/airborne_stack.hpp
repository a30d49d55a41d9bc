#pragma once
// A FlightStack in the air for the phase tests: a plan accepted, started at
// (0, 0, 0.3) (home: the take-off point), at its 1.8 m take-off height and
// exploring at t = 1 s. No dynamics: the tests set the estimates themselves.
#include <gtest/gtest.h>

#include <array>

#include "autonomy/flight_stack.hpp"

namespace mcq::testing {

class AirborneStack : public ::testing::Test {
 protected:
  void SetUp() override {
    mission::MissionPlan plan;
    plan.plan_id = "airborne";
    plan.time_budget_s = 600.0;
    ASSERT_TRUE(stack.offerPlan(plan, 0.0).accepted);
    est.p_W = {0, 0, 0.3};
    step(0.0);
    ASSERT_TRUE(stack.command(mission::CommandKind::Start, 0.0).accepted);
    step(0.005);
    ASSERT_EQ(stack.phase(), mission::Phase::TakeOff);
    est.p_W = {0, 0, 1.8};  // at take-off height
    step(1.0);
    ASSERT_EQ(stack.phase(), mission::Phase::Explore);
  }
  // One control step at t (scans keep coming).
  std::array<double, 8> step(double t) {
    est.t_s = t;
    stack.noteScan(t);
    return stack.step(est);
  }
  // Steps every 5 ms in [t0, t1).
  void fly(double t0, double t1) {
    for (double t = t0; t < t1 - 1e-9; t += 0.005) step(t);
  }
  autonomy::FlightStack stack;
  autonomy::VehicleEstimate est;
};

}  // namespace mcq::testing
