// Plan while flying vs the explore-stop-plan baseline (execution_gate.hpp).
#include <gtest/gtest.h>

#include "autonomy/execution_gate.hpp"

namespace mcq::autonomy {
namespace {

TEST(ExecutionGate, PlanWhileFlyingTakesEveryResultAtOnce) {
  ExecutionGate g;
  g.onStep(1.0, true, 0.8);
  EXPECT_TRUE(g.admit(false, 0.9)) << "a new goal replaces the one being flown";
  EXPECT_FALSE(g.holdsPosition());
  g.onStep(2.0, false, 0.0);
  EXPECT_TRUE(g.admit(false, 1.95));
  EXPECT_FALSE(g.holdsPosition()) << "the paper's vehicle never waits for a plan";
  EXPECT_EQ(g.deferred(), 0u);
}

TEST(ExecutionGate, StopAndPlanFliesTheGoalThenStopsForThePlanningTime) {
  ExecutionGate g({true, 2.0, 5.0});
  // Mission start: stopped at t = 0, the first plan comes from a scan >= 2 s.
  EXPECT_FALSE(g.admit(false, 1.9));
  EXPECT_TRUE(g.admit(false, 2.0));
  // En route from 2.1 s: nothing replaces the goal.
  g.onStep(2.1, true, 0.8);
  EXPECT_FALSE(g.holdsPosition());
  EXPECT_FALSE(g.admit(false, 5.0));
  EXPECT_FALSE(g.admit(false, 9.0));
  // Arrived at 10 s at 0.8 m/s: it holds, brakes, and is stopped at 11 s.
  g.onStep(10.0, false, 0.8);
  g.onStep(10.5, false, 0.3);
  EXPECT_TRUE(g.holdsPosition());
  EXPECT_DOUBLE_EQ(g.arrivedSince(), 10.0);
  EXPECT_LT(g.stoppedSince(), 0.0) << "still moving";
  EXPECT_FALSE(g.admit(false, 10.4)) << "not stopped yet";
  g.onStep(11.0, false, 0.05);
  g.onStep(11.005, false, 0.04);
  EXPECT_DOUBLE_EQ(g.stoppedSince(), 11.0) << "the stop time is the first step below the stop speed";
  EXPECT_FALSE(g.admit(false, 9.95)) << "a plan from before the stop";
  EXPECT_FALSE(g.admit(false, 12.9)) << "2 s after the arrival is not 2 s after the stop";
  EXPECT_TRUE(g.admit(false, 13.0));
  EXPECT_EQ(g.deferred(), 6u);
}

TEST(ExecutionGate, FirstSegmentCutsThePathAtItsLength) {
  const std::vector<Eigen::Vector3d> path{{0, 0, 0}, {3, 0, 0}, {3, 4, 0}, {3, 10, 0}};
  const auto s = firstSegment(path, 5.0);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(s[1].isApprox(Eigen::Vector3d(3, 0, 0)));
  EXPECT_TRUE(s[2].isApprox(Eigen::Vector3d(3, 2, 0))) << s[2].transpose();
  EXPECT_EQ(firstSegment(path, 100.0).size(), path.size()) << "a shorter path is flown whole";
  EXPECT_EQ(firstSegment(path, 3.0).size(), 2u) << "a cut at a vertex adds no zero-length segment";
  EXPECT_TRUE(firstSegment({}, 5.0).empty());
}

TEST(ExecutionGate, HomingIsNeverHeldUp) {
  ExecutionGate g({true, 5.0, 5.0});
  g.onStep(1.0, true, 0.8);
  EXPECT_TRUE(g.admit(true, 1.0));
  EXPECT_EQ(g.deferred(), 0u);
}

}  // namespace
}  // namespace mcq::autonomy
