// Landing at home: the descent is over home itself, not wherever homing ended
// (within home_radius_m of it). In the demo world the vehicle starts on a
// boulder whose edge is 0.65 m from the take-off point; landing 0.7 m off it
// slid down the boulder's side (a collision event). Landing in place (a land
// command, a failsafe) still descends where the vehicle is. No dynamics: the
// estimates are given, the phase and the position reference are checked.
#include <gtest/gtest.h>

#include "airborne_stack.hpp"

namespace {

using mcq::mission::CommandKind;
using mcq::mission::Phase;

class LandingAtHome : public mcq::testing::AirborneStack {
 protected:
  // Homing, ending 0.58 m from home (inside the 0.75 m home radius).
  void homeAndArriveOffset() {
    ASSERT_TRUE(stack.command(CommandKind::Home, 1.0).accepted);
    est.p_W = {0.5, 0.3, 1.8};
    fly(1.005, 1.1);
    ASSERT_EQ(stack.phase(), Phase::Landing);
  }
};

TEST_F(LandingAtHome, MovesOverHomeBeforeDescending) {
  homeAndArriveOffset();
  const auto r = stack.status().p_ref_W;
  EXPECT_NEAR(r.x(), 0.0, 1e-9);
  EXPECT_NEAR(r.y(), 0.0, 1e-9);
  EXPECT_NEAR(r.z(), 1.8, 1e-9) << "no descent while off home";
  // An exploration result that comes in now (no goal: homing is over) does
  // not move the hold to where the vehicle is.
  mcq::autonomy::ExplorationOutput none;
  none.t_s = 1.1;
  none.kind = mcq::autonomy::GoalKind::None;
  stack.applyExploration(none);
  // Hovering still while aligning is not landed (the landed check is speed).
  fly(1.1, 4.0);
  EXPECT_NEAR(stack.status().p_ref_W.x(), 0.0, 1e-9);
  EXPECT_NEAR(stack.status().p_ref_W.y(), 0.0, 1e-9);
  EXPECT_EQ(stack.phase(), Phase::Landing);
  EXPECT_NEAR(stack.status().p_ref_W.z(), 1.8, 1e-9);
  // Over home (within 0.15 m): down, over home.
  est.p_W = {0.1, 0.05, 1.8};
  fly(4.0, 4.1);
  const auto d = stack.status().p_ref_W;
  EXPECT_NEAR(d.x(), 0.0, 1e-9);
  EXPECT_NEAR(d.y(), 0.0, 1e-9);
  EXPECT_NEAR(d.z(), 1.8 - 0.5, 1e-9);
  // Touchdown: still for 1 s.
  est.p_W = {0.02, 0.01, 0.3};
  fly(4.1, 5.2);
  EXPECT_EQ(stack.phase(), Phase::Landed);
}

TEST_F(LandingAtHome, DescendsWhereItIsIfItCannotGetOverHome) {
  homeAndArriveOffset();
  fly(1.1, 15.9);  // held 0.58 m off home for 14.8 s (e.g. pushed by the APF)
  EXPECT_NEAR(stack.status().p_ref_W.z(), 1.8, 1e-9);
  fly(15.9, 16.2);
  const auto r = stack.status().p_ref_W;
  EXPECT_NEAR(r.x(), 0.5, 1e-9);
  EXPECT_NEAR(r.y(), 0.3, 1e-9);
  EXPECT_NEAR(r.z(), 1.3, 1e-9) << "after the 15 s timeout: down where it is";
}

TEST_F(LandingAtHome, ALandCommandLandsInPlace) {
  est.p_W = {3.0, 1.0, 1.8};
  fly(1.005, 1.1);
  ASSERT_TRUE(stack.command(CommandKind::Land, 1.1).accepted);
  fly(1.1, 1.2);
  ASSERT_EQ(stack.phase(), Phase::Landing);
  mcq::autonomy::ExplorationOutput none;
  none.t_s = 1.15;
  none.kind = mcq::autonomy::GoalKind::None;
  est.p_W = {3.2, 1.0, 1.8};  // drifted a little since the command
  step(1.2);
  stack.applyExploration(none);
  fly(1.2, 1.25);
  const auto r = stack.status().p_ref_W;
  EXPECT_NEAR(r.x(), 3.0, 1e-9);
  EXPECT_NEAR(r.y(), 1.0, 1e-9);
  EXPECT_NEAR(r.z(), 1.3, 1e-9);
}

}  // namespace
