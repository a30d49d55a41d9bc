// The flight stack on a lost navigation estimate (VehicleEstimate.dead_reckoned):
// failsafe hold after 0.5 s, landing in place after 5 s in failsafe, and the
// landed check on the vertical speed only (the dead-reckoned velocity carries
// the drift's error; the touchdown is in it exactly). No dynamics: the
// estimates are given, the phases and the rotor commands are checked.
#include <gtest/gtest.h>

#include <algorithm>

#include "airborne_stack.hpp"

namespace {

using mcq::mission::CommandKind;
using mcq::mission::Phase;

class EstimateLoss : public mcq::testing::AirborneStack {
};

TEST_F(EstimateLoss, HoldsThenLandsAndTheTouchdownIsSeenOnTheVerticalSpeed) {
  fly(1.005, 10.0);
  est.dead_reckoned = true;
  fly(10.0, 10.49);
  EXPECT_EQ(stack.phase(), Phase::Explore) << "shorter than 0.5 s";
  fly(10.49, 10.51);
  ASSERT_EQ(stack.phase(), Phase::Failsafe);
  fly(10.51, 15.5);
  ASSERT_EQ(stack.phase(), Phase::Failsafe);
  fly(15.5, 15.52);
  ASSERT_EQ(stack.phase(), Phase::Landing);
  // Descending, with a dead-reckoned sideways drift of 0.12 m/s.
  est.v_W = {0.12, 0.0, -0.5};
  fly(15.52, 18.0);
  EXPECT_EQ(stack.phase(), Phase::Landing);
  // On the floor: the vertical speed is back to (almost) zero, the drift stays.
  est.v_W = {0.12, 0.03, -0.02};
  fly(18.0, 18.99);
  EXPECT_EQ(stack.phase(), Phase::Landing) << "1 s to confirm";
  const auto omega = [&] {
    std::array<double, 8> w{};
    for (double t = 18.99; t < 19.1; t += 0.005) w = step(t);
    return w;
  }();
  EXPECT_EQ(stack.phase(), Phase::Landed);
  EXPECT_EQ(*std::max_element(omega.begin(), omega.end()), 0.0) << "rotors off once landed";
  EXPECT_TRUE(stack.missionEnded());
}

// With a fix the landed check stays the full speed: 0.12 m/s sideways is
// still moving.
TEST_F(EstimateLoss, WithAFixASidewaysSpeedIsNotLanded) {
  ASSERT_TRUE(stack.command(CommandKind::Land, 1.0).accepted);
  est.v_W = {0.12, 0.0, -0.02};
  fly(1.005, 5.0);
  EXPECT_EQ(stack.phase(), Phase::Landing);
  est.v_W = {0.02, 0.0, -0.02};
  fly(5.0, 6.1);
  EXPECT_EQ(stack.phase(), Phase::Landed);
}

// The IMU lost (VehicleEstimate.attitude_predicted, the attitude from the
// vehicle model, position and velocity still from fixes): the same failsafe,
// landing and vertical-speed landed check.
TEST_F(EstimateLoss, PredictedAttitudeHoldsThenLandsOnTheVerticalSpeed) {
  fly(1.005, 10.0);
  est.attitude_predicted = true;
  fly(10.0, 10.49);
  EXPECT_EQ(stack.phase(), Phase::Explore) << "shorter than 0.5 s";
  fly(10.49, 10.51);
  ASSERT_EQ(stack.phase(), Phase::Failsafe);
  EXPECT_EQ(stack.status().reason, "failsafe: state estimate lost, holding position");
  fly(10.51, 15.52);
  ASSERT_EQ(stack.phase(), Phase::Landing);
  est.v_W = {0.12, 0.0, -0.5};
  fly(15.52, 18.0);
  EXPECT_EQ(stack.phase(), Phase::Landing) << "descending is not landed";
  est.v_W = {0.12, 0.03, -0.02};
  fly(18.0, 19.1);
  EXPECT_EQ(stack.phase(), Phase::Landed);
  EXPECT_TRUE(stack.missionEnded());
}

TEST_F(EstimateLoss, TheEstimateBackBeforeLandingResumesTheMission) {
  est.dead_reckoned = true;
  fly(1.005, 3.0);
  ASSERT_EQ(stack.phase(), Phase::Failsafe);
  est.dead_reckoned = false;
  step(3.0);
  EXPECT_EQ(stack.phase(), Phase::Explore);
  EXPECT_EQ(stack.status().reason, "failsafe cleared: estimate and scans restored");
}

}  // namespace
