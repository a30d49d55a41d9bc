// The return speed that prices the way home (mission/energy.hpp) is measured
// while cruising along a path, not while the vehicle hovers in the last
// metres of one: in the demo, 19 s next to a re-position goal it
// could not get closer to pulled the speed down to 0.56 m/s against the
// 0.79 m/s it then flew home at.
#include <gtest/gtest.h>

#include "airborne_stack.hpp"

namespace mcq::autonomy {
namespace {

class ReturnSpeed : public mcq::testing::AirborneStack {
 protected:
  void battery(double t) {
    BatteryReading b;
    b.t_s = t;
    b.soc = 1.0;
    b.capacity_J = 1e7;  // the energy rule never sends it home here
    b.power_W = 200.0;
    stack.onBattery(b);
  }
  void result(double t, GoalKind kind, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
    ExplorationOutput out;
    out.t_s = t;
    out.kind = kind;
    out.goal_W = to;
    const int n = static_cast<int>((to - from).norm() / 0.5) + 1;
    for (int i = 0; i <= n; ++i) out.path_W.push_back(from + (to - from) * (static_cast<double>(i) / n));
    out.new_goal = true;
    out.frontiers_direct = 1;
    out.home_path_length_m = 100.0;
    stack.applyExploration(out);
  }
  // Cruise 20 s at 0.8 m/s along +x, then hover for 30 s 1.5 m short of a
  // re-position goal; the estimate home before and after the hover.
  std::pair<double, double> cruiseThenHover() {
    double t = 1.0;
    result(t, GoalKind::Direct, est.p_W, est.p_W + Eigen::Vector3d(40, 0, 0));
    est.v_W = {0.8, 0, 0};
    for (; t < 21.0; t += 0.005) {
      est.p_W.x() += 0.8 * 0.005;
      if (std::fmod(t, 0.1) < 0.005) battery(t);
      step(t);
    }
    const double before = stack.status().energy_to_home_J;
    result(t, GoalKind::Reposition, est.p_W, est.p_W + Eigen::Vector3d(1.5, 0, 0));
    est.v_W.setZero();
    for (; t < 51.0; t += 0.005) {
      if (std::fmod(t, 0.1) < 0.005) battery(t);
      step(t);
    }
    return {before, stack.status().energy_to_home_J};
  }
};

TEST_F(ReturnSpeed, HoveringAtTheEndOfAPathDoesNotSlowTheWayHome) {
  const auto [before, after] = cruiseThenHover();
  ASSERT_GT(before, 0.0);
  EXPECT_NEAR(after / before, 1.0, 0.01) << before << " J, then " << after << " J";
}

class ReturnSpeedUngated : public ReturnSpeed {
 protected:
  static FlightStackConfig ungated() {
    FlightStackConfig c;
    c.energy_speed_min_remaining_m = 0.0;  // every following sample (no gate)
    return c;
  }
  void SetUp() override {
    stack = FlightStack(ungated());
    ReturnSpeed::SetUp();
  }
};

TEST_F(ReturnSpeedUngated, WithoutTheGateTheHoverWouldPriceTheWayHomeSlower) {
  const auto [before, after] = cruiseThenHover();
  ASSERT_GT(before, 0.0);
  EXPECT_GT(after / before, 1.2) << before << " J, then " << after << " J";
}

}  // namespace
}  // namespace mcq::autonomy
