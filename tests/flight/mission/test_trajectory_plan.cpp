// Trajectory plans (docs/mission.md): validation names the point and the
// field; equality covers the points; the supervisor homes when one is flown.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "mission/supervisor.hpp"
#include "mission/validate.hpp"

namespace mcq::mission {
namespace {

MissionPlan trajectoryPlan() {
  MissionPlan p;
  p.plan_id = "traj";
  p.max_speed_m_s = 1.0;
  p.trajectory = {{0.0, {0, 0, 0}}, {5.0, {0, 0, 0}}, {5.0, {4, 0, 0}}, {9.0, {4, 3, 0}}};
  return p;
}

std::string fields(const std::vector<PlanIssue>& v) {
  std::string s;
  for (const auto& i : v) s += i.field + " ";
  return s;
}

TEST(TrajectoryPlan, AStepAndATimedSegmentAreValid) {
  const auto issues = validatePlan(trajectoryPlan());
  EXPECT_TRUE(issues.empty()) << formatIssues(issues);
}

TEST(TrajectoryPlan, BadPointsNameTheirField) {
  auto p = trajectoryPlan();
  p.trajectory[2].t_s = 4.0;  // before point 1
  EXPECT_EQ(fields(validatePlan(p)), "trajectory[2].t_s ");
  p = trajectoryPlan();
  p.trajectory[3].p_H.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fields(validatePlan(p)), "trajectory[3].p_H ");
  p = trajectoryPlan();
  p.trajectory[3].t_s = 6.0;  // 3 m in 1 s at a 1 m/s limit
  const auto issues = validatePlan(p);
  ASSERT_EQ(fields(issues), "trajectory[3] ");
  EXPECT_NE(issues[0].message.find("above max_speed_m_s"), std::string::npos) << issues[0].message;
  p = trajectoryPlan();
  p.trajectory[0].t_s = -1.0;
  EXPECT_EQ(fields(validatePlan(p)), "trajectory[0].t_s ");
  p = trajectoryPlan();
  p.trajectory[3].t_s = p.time_budget_s + 1.0;
  EXPECT_EQ(fields(validatePlan(p)), "trajectory[3].t_s ");
  p = trajectoryPlan();
  p.trajectory[1].p_H = {2000, 0, 0};
  EXPECT_NE(fields(validatePlan(p)).find("trajectory[1].p_H"), std::string::npos);
}

TEST(TrajectoryPlan, HeadingsAreCheckedWhereGiven) {
  auto p = trajectoryPlan();
    p.trajectory[0].has_yaw = true;
  p.trajectory[0].yaw_rad = 3.0;
  p.trajectory[1].has_yaw = true;
  p.trajectory[1].yaw_rad = -3.0;  // 0.28 rad the shorter way in 5 s: fine
  EXPECT_TRUE(validatePlan(p).empty()) << formatIssues(validatePlan(p));
  p.trajectory[1].yaw_rad = 0.0;   // 3 rad in 5 s = 0.6 rad/s
  auto issues = validatePlan(p);
  ASSERT_EQ(fields(issues), "trajectory[1].yaw_rad ");
  EXPECT_NE(issues[0].message.find("above the yaw rate limit 0.5 rad/s"), std::string::npos) << issues[0].message;
  p.trajectory[1].has_yaw = false;  // not given: not checked (the flight keeps the previous heading)
  EXPECT_TRUE(validatePlan(p).empty());
  p.trajectory[2].has_yaw = true;   // a heading step at one time is allowed
  p.trajectory[2].yaw_rad = 1.0;
  p.trajectory[1].has_yaw = true;
  p.trajectory[1].yaw_rad = 3.0;
  EXPECT_TRUE(validatePlan(p).empty()) << formatIssues(validatePlan(p));
  p.trajectory[3].has_yaw = true;
  p.trajectory[3].yaw_rad = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fields(validatePlan(p)), "trajectory[3].yaw_rad ");
  p.trajectory[3].has_yaw = false;  // an unused value is not looked at
  EXPECT_TRUE(validatePlan(p).empty());
}

TEST(TrajectoryPlan, EqualityCoversThePoints) {
  auto a = trajectoryPlan(), b = trajectoryPlan();
  EXPECT_TRUE(samePlanContent(a, b));
  b.trajectory[1].p_H.y() = 0.1;
  EXPECT_FALSE(samePlanContent(a, b));
  b = trajectoryPlan();
  b.trajectory.pop_back();
  EXPECT_FALSE(samePlanContent(a, b));
  b = trajectoryPlan();
  b.trajectory[2].yaw_rad = 1.0;  // not given: not compared
  EXPECT_TRUE(samePlanContent(a, b));
  b.trajectory[2].has_yaw = true;
  EXPECT_FALSE(samePlanContent(a, b));
}

TEST(TrajectoryPlan, SupervisorHomesWhenTheTrajectoryIsFlown) {
  MissionSupervisor s;
  ASSERT_TRUE(s.offerPlan(trajectoryPlan(), 0.0).accepted);
  SupervisorInput in;
  in.energy_remaining_J = 5e5;
  in.energy_capacity_J = 5.4e5;
  s.update(in);
  ASSERT_TRUE(s.command(CommandKind::Start, 0.0).accepted);
  in.t_s = 1.0;
  in.landed = false;
  in.takeoff_height_reached = true;
  s.update(in);
  ASSERT_EQ(s.phase(), Phase::Explore);
  in.t_s = 2.0;
  s.update(in);
  EXPECT_EQ(s.phase(), Phase::Explore);
  in.t_s = 3.0;
  in.trajectory_complete = true;
  s.update(in);
  EXPECT_EQ(s.phase(), Phase::Homing);
  EXPECT_EQ(s.lastReason(), "trajectory flown: homing");
}

}  // namespace
}  // namespace mcq::mission
