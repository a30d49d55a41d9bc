// The trajectory plan's reference (flight/autonomy/trajectory.hpp).
#include <cmath>

#include <gtest/gtest.h>

#include "autonomy/trajectory.hpp"

namespace mcq::autonomy {
namespace {

const std::vector<mission::TrajectoryPoint> kPoints = {
    {1.0, {0, 0, 0}}, {3.0, {0, 0, 0}}, {3.0, {4, 0, 0}}, {5.0, {4, 2, 0}}};
const Eigen::Vector3d kOrigin(10, 20, 1.5);

TEST(Trajectory, HoldsTheFirstPointBeforeItAndTheLastAfter) {
  auto s = sampleTrajectory(kPoints, kOrigin, 0.0);
  EXPECT_TRUE(s.p_W.isApprox(kOrigin));
  EXPECT_TRUE(s.v_W.isZero());
  EXPECT_FALSE(s.done);
  s = sampleTrajectory(kPoints, kOrigin, 7.0);
  EXPECT_TRUE(s.p_W.isApprox(kOrigin + Eigen::Vector3d(4, 2, 0)));
  EXPECT_TRUE(s.v_W.isZero());
  EXPECT_TRUE(s.done);
}

TEST(Trajectory, TwoPointsAtOneTimeAreAStep) {
  EXPECT_TRUE(sampleTrajectory(kPoints, kOrigin, 2.999).p_W.isApprox(kOrigin));
  const auto s = sampleTrajectory(kPoints, kOrigin, 3.0);
  EXPECT_TRUE(s.p_W.isApprox(kOrigin + Eigen::Vector3d(4, 0, 0)));
}

TEST(Trajectory, LinearBetweenPointsWithItsVelocity) {
  const auto s = sampleTrajectory(kPoints, kOrigin, 4.5);
  EXPECT_TRUE(s.p_W.isApprox(kOrigin + Eigen::Vector3d(4, 1.5, 0)));
  EXPECT_TRUE(s.v_W.isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_FALSE(s.done);
}

TEST(Trajectory, EmptyIsDoneAtTheOrigin) {
  const auto s = sampleTrajectory({}, kOrigin, 1.0);
  EXPECT_TRUE(s.done);
  EXPECT_TRUE(s.p_W.isApprox(kOrigin));
}


TEST(Trajectory, HeadingCarriedForwardAndTurnedTheShorterWay) {
  std::vector<mission::TrajectoryPoint> pts = {
      {0.0, {0, 0, 0}}, {2.0, {0, 0, 0}, true, 3.0}, {4.0, {0, 0, 0}}, {6.0, {0, 0, 0}, true, -3.0}};
  const auto yaw = resolveTrajectoryYaw(pts, 0.5);
  ASSERT_EQ(yaw.size(), 4u);
  EXPECT_DOUBLE_EQ(yaw[0], 0.5);   // before any heading: the one held
  EXPECT_DOUBLE_EQ(yaw[1], 3.0);
  EXPECT_DOUBLE_EQ(yaw[2], 3.0);   // carried forward
  EXPECT_DOUBLE_EQ(yaw[3], -3.0);
  EXPECT_NEAR(sampleTrajectory(pts, kOrigin, 1.0, &yaw).yaw_rad, 1.75, 1e-12);
  EXPECT_NEAR(sampleTrajectory(pts, kOrigin, 3.0, &yaw).yaw_rad, 3.0, 1e-12);
  // 3.0 -> -3.0 is 0.283 rad through pi, not 6 rad the other way.
  const double mid = sampleTrajectory(pts, kOrigin, 5.0, &yaw).yaw_rad;
  EXPECT_NEAR(mid, 3.0 + 0.5 * (2.0 * M_PI - 6.0), 1e-12);
  EXPECT_NEAR(sampleTrajectory(pts, kOrigin, 9.0, &yaw).yaw_rad, -3.0, 1e-12);
  EXPECT_DOUBLE_EQ(sampleTrajectory(pts, kOrigin, 5.0).yaw_rad, 0.0);  // without headings
}

}  // namespace
}  // namespace mcq::autonomy
