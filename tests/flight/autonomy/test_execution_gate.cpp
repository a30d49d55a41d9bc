// Plan while flying vs the explore-stop-plan baseline (execution_gate.hpp).
#include <gtest/gtest.h>

#include "autonomy/execution_gate.hpp"

namespace mcq::autonomy {
namespace {

TEST(ExecutionGate, PlanWhileFlyingTakesEveryResultAtOnce) {
  ExecutionGate g;
  g.onStep(1.0, true);
  EXPECT_TRUE(g.admit(false, 0.9)) << "a new goal replaces the one being flown";
  EXPECT_FALSE(g.holdsPosition());
  g.onStep(2.0, false);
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
  g.onStep(2.1, true);
  EXPECT_FALSE(g.holdsPosition());
  EXPECT_FALSE(g.admit(false, 5.0));
  EXPECT_FALSE(g.admit(false, 9.0));
  // Arrived at 10 s: it holds, and plans from scans taken 2 s after the stop.
  g.onStep(10.0, false);
  g.onStep(10.005, false);
  EXPECT_TRUE(g.holdsPosition());
  EXPECT_DOUBLE_EQ(g.stoppedSince(), 10.0) << "the stop time is the first step stopped";
  EXPECT_FALSE(g.admit(false, 9.95)) << "a plan from before the stop";
  EXPECT_FALSE(g.admit(false, 11.9));
  EXPECT_TRUE(g.admit(false, 12.0));
  EXPECT_EQ(g.deferred(), 5u);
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
  g.onStep(1.0, true);
  EXPECT_TRUE(g.admit(true, 1.0));
  EXPECT_EQ(g.deferred(), 0u);
}

}  // namespace
}  // namespace mcq::autonomy
