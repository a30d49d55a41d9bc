// The trajectory plan's reference (flight/autonomy/trajectory.hpp).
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

}  // namespace
}  // namespace mcq::autonomy
