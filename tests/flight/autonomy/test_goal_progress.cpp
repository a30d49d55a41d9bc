// The progress watch on the goal flown (autonomy/goal_progress.hpp), alone and
// in the exploration pipeline: a vehicle that does not get closer to its
// frontier for stall_s gives it up and chooses another; one that does, keeps it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/goal_progress.hpp"

namespace mcq::autonomy {
namespace {

TEST(GoalProgress, StallsOnlyAfterStallTimeWithoutProgress) {
  GoalProgress g({8.0, 0.5});
  EXPECT_FALSE(g.stalled(0.0, 10.0));  // not started
  g.start(0.0, 10.0);
  EXPECT_FALSE(g.stalled(7.9, 9.6));   // 0.4 m closer: not progress yet
  EXPECT_TRUE(g.stalled(8.0, 9.6));
  g.start(10.0, 10.0);
  EXPECT_FALSE(g.stalled(5.0 + 10.0, 9.4));  // 0.6 m closer: progress, the clock restarts
  EXPECT_FALSE(g.stalled(12.9 + 10.0, 9.5));
  EXPECT_TRUE(g.stalled(13.0 + 10.0, 9.5));
  // Moving away is no progress; NaN is no progress.
  g.start(0.0, 5.0);
  EXPECT_FALSE(g.stalled(4.0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(g.stalled(8.0, 7.0));
  g.stop();
  EXPECT_FALSE(g.stalled(100.0, 7.0));
  GoalProgress off({0.0, 0.5});
  off.start(0.0, 1.0);
  EXPECT_FALSE(off.stalled(1e6, 1.0));
}

// A scan of a corridor along +x (y in [-2, 2] m, z in [0, 3] m, closed behind
// at x = -3 m), its lidar returns out to x = 12 m: beyond, unknown, so the
// corridor's far end is a directly accessible frontier ahead of a vehicle at
// (0, 0, 1.5) flying +x.
std::vector<Eigen::Vector3f> corridorScan() {
  std::vector<Eigen::Vector3f> pts;
  for (double x = -3.0; x <= 12.0; x += 0.1) {
    for (double s = -2.0; s <= 2.0; s += 0.1) {
      pts.emplace_back(x, s, 0.0);
      pts.emplace_back(x, s, 3.0);
    }
    for (double z = 0.0; z <= 3.0; z += 0.1) {
      pts.emplace_back(x, -2.0, z);
      pts.emplace_back(x, 2.0, z);
    }
  }
  for (double y = -2.0; y <= 2.0; y += 0.1)
    for (double z = 0.0; z <= 3.0; z += 0.1) pts.emplace_back(-3.0, y, z);
  return pts;
}

ExplorationInput inputAt(double t_s, const Eigen::Vector3d& p_W, const std::vector<Eigen::Vector3f>& scan) {
  ExplorationInput in;
  in.t_s = t_s;
  in.points_W = scan;
  in.origin_W = p_W;
  in.p_W = p_W;
  in.v_fwd_W = Eigen::Vector3d::UnitX();
  in.explore = true;
  return in;
}

TEST(GoalProgress, PipelineSetsAsideAGoalTheVehicleDoesNotGetCloserTo) {
  ExplorationPipelineConfig c;
  c.goal_progress = {8.0, 0.5};
  ExplorationPipeline pipe(c);
  const auto scan = corridorScan();
  const Eigen::Vector3d p(0.0, 0.0, 1.5);
  ExplorationOutput first = pipe.run(inputAt(0.0, p, scan));
  ASSERT_EQ(first.kind, GoalKind::Direct) << first.note;
  ASSERT_GT(first.goal_W.x(), 4.0) << first.goal_W.transpose();
  // The vehicle hovers where it is (held by something the planner does not
  // see): the goal stays for 8 s, then is given up.
  double stalled_at = -1.0;
  Eigen::Vector3d stalled_goal = Eigen::Vector3d::Zero();
  ExplorationOutput out;
  for (int i = 1; i <= 100 && stalled_at < 0; ++i) {
    out = pipe.run(inputAt(0.1 * i, p, scan));
    if (out.goal_stalled) {
      stalled_at = out.t_s;
      stalled_goal = out.stalled_goal_W;
    } else {
      EXPECT_NE(out.kind, GoalKind::None) << "t = " << out.t_s << ": " << out.note;
    }
  }
  ASSERT_GT(stalled_at, 0.0) << "never stalled";
  EXPECT_NEAR(stalled_at, 8.0, 0.05);
  EXPECT_EQ(out.stalled_goals, 1u);
  EXPECT_LT((stalled_goal - first.goal_W).norm(), c.goal_change_m);
  // What it flies to now is not the goal it gave up: another cluster's view
  // point (those of neighbouring 2 m cubes can be 1.0 m apart; with the goal
  // ceiling, view points within the clearance of the corridor's rock ceiling
  // are not goals, and the next choice is the neighbouring cube's).
  const double other_m = 1.0 - 1e-6;
  if (out.kind != GoalKind::None) {
    EXPECT_GT((out.goal_W - stalled_goal).norm(), other_m) << out.goal_W.transpose();
  }
  for (int i = 1; i <= 20; ++i) {
    const ExplorationOutput o = pipe.run(inputAt(stalled_at + 0.1 * i, p, scan));
    if (o.kind != GoalKind::None) {
      EXPECT_GT((o.goal_W - stalled_goal).norm(), other_m) << "t = " << o.t_s << ": " << o.goal_W.transpose();
    }
  }
}

TEST(GoalProgress, PipelineKeepsAGoalTheVehicleApproaches) {
  ExplorationPipelineConfig c;
  c.goal_progress = {8.0, 0.5};
  ExplorationPipeline pipe(c);
  const auto scan = corridorScan();
  // 0.1 m/s towards the far end: slow, but 0.8 m closer every 8 s.
  for (int i = 0; i <= 200; ++i) {
    const Eigen::Vector3d p(0.01 * i, 0.0, 1.5);
    const ExplorationOutput out = pipe.run(inputAt(0.1 * i, p, scan));
    EXPECT_FALSE(out.goal_stalled) << "t = " << out.t_s;
    EXPECT_EQ(out.stalled_goals, 0u);
  }
}

}  // namespace
}  // namespace mcq::autonomy
