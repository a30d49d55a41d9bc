#include <string>

#include <gtest/gtest.h>

#include "mission/energy.hpp"
#include "mission/supervisor.hpp"

namespace mcq::mission {
namespace {

class SupervisorTest : public ::testing::Test {
 protected:
  SupervisorTest() {
    plan.plan_id = "p";
    plan.version = 1;
    plan.time_budget_s = 600.0;
    plan.battery_reserve_frac = 0.2;
    in.energy_remaining_J = cfg.battery_capacity_J;
    in.energy_to_home_J = 0.0;
  }

  void step(double t_s) {
    in.t_s = t_s;
    sup.update(in);
  }

  // Plan accepted, started at t=0, take-off done at t=1: phase Explore.
  void toExplore() {
    ASSERT_TRUE(sup.offerPlan(plan, 0.0).accepted);
    step(0.0);
    ASSERT_TRUE(sup.command(CommandKind::Start, 0.0).accepted);
    in.landed = false;
    in.p_W = {0, 0, 1.5};
    in.takeoff_height_reached = true;
    step(1.0);
    ASSERT_EQ(sup.phase(), Phase::Explore);
  }

  SupervisorConfig cfg;
  MissionSupervisor sup{cfg};
  MissionPlan plan;
  SupervisorInput in;
};

TEST_F(SupervisorTest, StartNeedsAPlan) {
  step(0.0);
  const auto d = sup.command(CommandKind::Start, 0.0);
  EXPECT_FALSE(d.accepted);
  EXPECT_EQ(d.reason, "start rejected: no plan accepted");
  EXPECT_EQ(sup.phase(), Phase::Idle);
}

TEST_F(SupervisorTest, InvalidPlanRejectedWithIssues) {
  plan.max_speed_m_s = 5.0;
  const auto d = sup.offerPlan(plan, 0.0);
  EXPECT_FALSE(d.accepted);
  ASSERT_EQ(d.issues.size(), 1u);
  EXPECT_EQ(d.issues[0].field, "max_speed_m_s");
  EXPECT_NE(d.reason.find("max_speed_m_s"), std::string::npos);
  EXPECT_FALSE(sup.hasPlan());
}

TEST_F(SupervisorTest, FullMissionTimeBudgetToLanded) {
  toExplore();
  step(599.9);
  EXPECT_EQ(sup.phase(), Phase::Explore);
  EXPECT_NEAR(sup.missionTime_s(), 599.9, 1e-9);
  step(600.0);
  EXPECT_EQ(sup.phase(), Phase::Homing);
  EXPECT_NE(sup.lastReason().find("time budget"), std::string::npos) << sup.lastReason();
  in.p_W = {0.5, 0.4, 1.5};  // 0.64 m horizontally from home: inside 0.75 m
  step(650.0);
  EXPECT_EQ(sup.phase(), Phase::Landing);
  in.landed = true;
  step(660.0);
  EXPECT_EQ(sup.phase(), Phase::Landed);
  step(700.0);
  EXPECT_NEAR(sup.missionTime_s(), 660.0, 1e-9);  // frozen once landed
  const auto tr = sup.takeTransitions();
  ASSERT_EQ(tr.size(), 5u);  // takeoff, explore, homing, landing, landed
  EXPECT_EQ(tr[2].from, Phase::Explore);
  EXPECT_EQ(tr[2].to, Phase::Homing);
  EXPECT_TRUE(sup.takeTransitions().empty());
}

TEST_F(SupervisorTest, HomeIsStartPositionOrPlanHome) {
  in.p_W = {3, 4, 0};
  toExplore();
  EXPECT_EQ(sup.home_W(), Eigen::Vector3d(3, 4, 0));
  MissionSupervisor s2{cfg};
  plan.home_at_start = false;
  plan.home_W = {-1, 2, 0};
  ASSERT_TRUE(s2.offerPlan(plan, 0).accepted);
  s2.update(in);
  ASSERT_TRUE(s2.command(CommandKind::Start, 0).accepted);
  EXPECT_EQ(s2.home_W(), Eigen::Vector3d(-1, 2, 0));
}

// A long out-and-back: the vehicle flies away at v with power P. Homing must
// start at the analytic crossover of "energy left" and "energy home + reserve"
// (minus the look-ahead), and the real return must arrive with the reserve.
TEST_F(SupervisorTest, EnergyAwareReturnBeforeBatteryRunsOut) {
  plan.time_budget_s = 3600.0;
  const double P = 400.0, v = 0.8, dt = 0.05;
  EnergyModelConfig em;
  em.return_speed_m_s = v;
  toExplore();
  const double E0 = cfg.battery_capacity_J;
  const double reserve = plan.battery_reserve_frac * E0;
  EXPECT_NEAR(sup.reserve_J(), reserve, 1e-9);
  in.power_W = P;
  double t = 1.0, x = 0.0, E = E0;
  while (sup.phase() == Phase::Explore && t < 3600.0) {
    t += dt;
    x += v * dt;
    E -= P * dt;
    in.p_W = {x, 0, 1.5};
    in.energy_remaining_J = E;
    in.energy_to_home_J = energyToHome_J(x, P, em);
    step(t);
  }
  ASSERT_EQ(sup.phase(), Phase::Homing);
  EXPECT_NE(sup.lastReason().find("energy"), std::string::npos) << sup.lastReason();
  // Flight starts at t = 1 s; with s = t - 1 the crossover is
  // E0 - P s - P t_lookahead = k v s + P (t_turn + t_land) + reserve, k = P/v (1+m).
  const double k = energyPerMetre_J_m(P, em);
  const double t_star =
      1.0 + (E0 - P * cfg.energy_lookahead_s - P * (em.turn_time_s + em.landing_time_s) - reserve) / (P + k * v);
  EXPECT_NEAR(t, t_star, 2 * dt);
  EXPECT_GT(t, 450.0);  // with energy left it kept exploring for a long time
  // Fly home at v with the same power, then land.
  const double E_arrive = E - P * (x / v) - P * (em.turn_time_s + em.landing_time_s);
  EXPECT_GE(E_arrive, reserve) << "stranded: arrived with " << E_arrive << " J";
}

TEST_F(SupervisorTest, NoReachableFrontierEndsCleanlyButIgnoresGlitch) {
  toExplore();
  in.no_reachable_frontier = true;
  step(10.0);
  step(11.0);  // 1 s < 2 s confirmation
  EXPECT_EQ(sup.phase(), Phase::Explore);
  in.no_reachable_frontier = false;
  step(11.5);
  in.no_reachable_frontier = true;
  step(12.0);
  step(13.9);
  EXPECT_EQ(sup.phase(), Phase::Explore);
  step(14.0);
  EXPECT_EQ(sup.phase(), Phase::Homing);
  EXPECT_EQ(sup.lastReason(), "exploration complete: no reachable frontier");
}

TEST_F(SupervisorTest, RepositionAndBack) {
  toExplore();
  in.reposition_active = true;
  step(5.0);
  EXPECT_EQ(sup.phase(), Phase::Reposition);
  in.reposition_active = false;
  step(6.0);
  EXPECT_EQ(sup.phase(), Phase::Explore);
}

TEST_F(SupervisorTest, CommandsPerPhase) {
  step(0.0);
  auto d = sup.command(CommandKind::Pause, 0);
  EXPECT_FALSE(d.accepted);
  EXPECT_EQ(d.reason, "pause rejected: not flying");
  EXPECT_EQ(sup.command(CommandKind::Abort, 0).reason, "abort rejected: not flying");
  EXPECT_EQ(sup.command(CommandKind::Resume, 0).reason, "resume rejected: not paused (phase is idle)");
  toExplore();
  d = sup.command(CommandKind::Start, 2);
  EXPECT_FALSE(d.accepted);
  EXPECT_EQ(d.reason, "start rejected: mission already running (phase is explore)");
  EXPECT_TRUE(sup.command(CommandKind::Pause, 2).accepted);
  EXPECT_EQ(sup.phase(), Phase::Paused);
  EXPECT_TRUE(sup.command(CommandKind::Pause, 2).accepted);  // idempotent
  EXPECT_TRUE(sup.command(CommandKind::Resume, 3).accepted);
  EXPECT_EQ(sup.phase(), Phase::Explore);
  EXPECT_TRUE(sup.command(CommandKind::Home, 4).accepted);
  EXPECT_EQ(sup.phase(), Phase::Homing);
  EXPECT_EQ(sup.command(CommandKind::Home, 4).reason, "already homing");
  EXPECT_TRUE(sup.command(CommandKind::Pause, 5).accepted);
  EXPECT_TRUE(sup.command(CommandKind::Resume, 6).accepted);
  EXPECT_EQ(sup.phase(), Phase::Homing);  // resumes what was paused
  EXPECT_TRUE(sup.command(CommandKind::Land, 7).accepted);
  EXPECT_EQ(sup.phase(), Phase::Landing);
  d = sup.command(CommandKind::Pause, 7);
  EXPECT_FALSE(d.accepted);
  EXPECT_EQ(d.reason, "pause rejected: cannot pause while landing");
  EXPECT_EQ(sup.command(CommandKind::Home, 7).reason, "home rejected: cannot go home while landing");
  EXPECT_TRUE(sup.command(CommandKind::Abort, 8).accepted);
  EXPECT_EQ(sup.phase(), Phase::Aborted);
  EXPECT_EQ(sup.command(CommandKind::Land, 8).reason, "land rejected: aborted: already landing in place");
  EXPECT_FALSE(sup.command(CommandKind::Start, 8).accepted);  // still in the air
  in.landed = true;
  step(20.0);
  EXPECT_EQ(sup.phase(), Phase::Aborted);
  EXPECT_EQ(sup.lastReason(), "aborted: landed in place");
  EXPECT_TRUE(sup.command(CommandKind::Start, 30).accepted);  // a fresh mission
  EXPECT_EQ(sup.phase(), Phase::TakeOff);
  EXPECT_NEAR(sup.missionTime_s(), 0.0, 1e-12);
}

TEST_F(SupervisorTest, TimeBudgetEndsAPause) {
  toExplore();
  ASSERT_TRUE(sup.command(CommandKind::Pause, 100).accepted);
  step(599.0);
  EXPECT_EQ(sup.phase(), Phase::Paused);
  step(600.0);
  EXPECT_EQ(sup.phase(), Phase::Homing);
}

TEST_F(SupervisorTest, SamePlanTwiceIsHarmlessNewVersionInFlightRejected) {
  toExplore();
  step(50.0);
  auto d = sup.offerPlan(plan, 50.0);
  EXPECT_TRUE(d.accepted);
  EXPECT_EQ(d.reason, "plan 'p' v1 already accepted");
  EXPECT_EQ(sup.phase(), Phase::Explore);
  step(51.0);
  EXPECT_NEAR(sup.missionTime_s(), 51.0, 1e-9);  // no reset

  MissionPlan v2 = plan;
  v2.version = 2;
  v2.max_speed_m_s = 1.5;
  d = sup.offerPlan(v2, 52.0);
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.reason.find("flying (phase explore)"), std::string::npos) << d.reason;
  EXPECT_EQ(sup.plan().version, 1u);

  MissionPlan tampered = plan;
  tampered.time_budget_s = 100.0;
  d = sup.offerPlan(tampered, 53.0);
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.reason.find("different content"), std::string::npos) << d.reason;

  ASSERT_TRUE(sup.command(CommandKind::Land, 60).accepted);
  in.landed = true;
  step(70.0);
  ASSERT_EQ(sup.phase(), Phase::Landed);
  EXPECT_TRUE(sup.offerPlan(v2, 80.0).accepted);
  EXPECT_EQ(sup.plan().version, 2u);
}

TEST_F(SupervisorTest, FailsafeHoldsThenRecoversOrLands) {
  toExplore();
  in.estimate_ok = false;
  step(10.0);
  step(10.3);
  EXPECT_EQ(sup.phase(), Phase::Explore);  // shorter than 0.5 s
  step(10.5);
  EXPECT_EQ(sup.phase(), Phase::Failsafe);
  EXPECT_EQ(sup.lastReason(), "failsafe: state estimate lost, holding position");
  EXPECT_FALSE(sup.command(CommandKind::Home, 11).accepted);
  in.estimate_ok = true;
  step(12.0);
  EXPECT_EQ(sup.phase(), Phase::Explore);
  in.scans_ok = false;
  step(20.0);
  step(20.5);
  ASSERT_EQ(sup.phase(), Phase::Failsafe);
  step(30.4);
  EXPECT_EQ(sup.phase(), Phase::Failsafe);
  step(30.5);
  EXPECT_EQ(sup.phase(), Phase::Landing);
  EXPECT_NE(sup.lastReason().find("lidar scans lost"), std::string::npos) << sup.lastReason();
}

// A lost state estimate: hold on dead reckoning, land after
// failsafe_estimate_land_after_s (5 s, sooner than a scan loss: the hold
// drifts); a landing is not undone when the estimate comes back; from
// homing the failsafe returns to homing.
TEST_F(SupervisorTest, EstimateLossHoldsThenLandsSoonerThanAScanLoss) {
  toExplore();
  in.estimate_ok = false;
  step(10.0);
  step(10.5);
  ASSERT_EQ(sup.phase(), Phase::Failsafe);
  step(15.4);
  EXPECT_EQ(sup.phase(), Phase::Failsafe) << "4.9 s in failsafe";
  step(15.5);
  ASSERT_EQ(sup.phase(), Phase::Landing);
  EXPECT_EQ(sup.lastReason(), "failsafe: state estimate lost for 5.5 s, landing in place");
  in.estimate_ok = true;
  step(16.0);
  EXPECT_EQ(sup.phase(), Phase::Landing) << "the landing goes on when the estimate returns";
  in.landed = true;
  step(20.0);
  EXPECT_EQ(sup.phase(), Phase::Landed);
}

TEST_F(SupervisorTest, EstimateLossWhileHomingReturnsToHoming) {
  toExplore();
  ASSERT_TRUE(sup.command(CommandKind::Home, 5.0).accepted);
  in.p_W = {10, 0, 1.5};  // far from home
  in.estimate_ok = false;
  step(6.0);
  step(6.5);
  ASSERT_EQ(sup.phase(), Phase::Failsafe);
  in.estimate_ok = true;
  step(8.0);
  EXPECT_EQ(sup.phase(), Phase::Homing);
  EXPECT_EQ(sup.lastReason(), "failsafe cleared: estimate and scans restored");
}

TEST_F(SupervisorTest, EstimateLostDuringAScanLossLandsOnTheEstimateTime) {
  toExplore();
  in.scans_ok = false;
  step(10.0);
  step(10.5);
  ASSERT_EQ(sup.phase(), Phase::Failsafe);
  step(14.0);
  EXPECT_EQ(sup.phase(), Phase::Failsafe);
  in.estimate_ok = false;  // 3.5 s into the failsafe
  step(15.4);
  EXPECT_EQ(sup.phase(), Phase::Failsafe);
  step(15.5);  // 5 s into the failsafe, both lost
  EXPECT_EQ(sup.phase(), Phase::Landing);
}

TEST_F(SupervisorTest, GeofenceBreachSendsHome) {
  plan.geofence.enabled = true;
  plan.geofence.min_W = {-10, -10, -5};
  plan.geofence.max_W = {10, 10, 5};
  toExplore();
  in.p_W = {10.5, 0, 1.5};
  step(5.0);
  EXPECT_EQ(sup.phase(), Phase::Homing);
  EXPECT_EQ(sup.lastReason(), "geofence breached");
}

TEST_F(SupervisorTest, LinkLossIgnoredByDefaultOrSendsHomeIfConfigured) {
  toExplore();
  in.link_ok = false;
  step(10.0);
  step(100.0);
  EXPECT_EQ(sup.phase(), Phase::Explore);

  cfg.link_loss_home_after_s = 30.0;
  MissionSupervisor s2{cfg};
  ASSERT_TRUE(s2.offerPlan(plan, 0).accepted);
  in.link_ok = true;
  in.t_s = 0;
  s2.update(in);
  ASSERT_TRUE(s2.command(CommandKind::Start, 0).accepted);
  in.t_s = 1;
  s2.update(in);
  ASSERT_EQ(s2.phase(), Phase::Explore);
  in.link_ok = false;
  in.t_s = 10;
  s2.update(in);
  in.t_s = 40;
  s2.update(in);
  EXPECT_EQ(s2.phase(), Phase::Homing);
}

}  // namespace
}  // namespace mcq::mission

namespace mcq::mission {
namespace {

TEST(SupervisorCapacity, InputCapacityOverridesConfigForTheReserve) {
  MissionSupervisor s;
  MissionPlan p;
  p.plan_id = "c";
  p.battery_reserve_frac = 0.25;
  ASSERT_TRUE(s.offerPlan(p, 0).accepted);
  EXPECT_DOUBLE_EQ(s.reserve_J(), 0.25 * SupervisorConfig{}.battery_capacity_J);
  SupervisorInput in;
  in.energy_capacity_J = 2.0e5;
  in.energy_remaining_J = 2.0e5;
  s.update(in);
  EXPECT_DOUBLE_EQ(s.reserve_J(), 5.0e4);
  // Starting with less than the reserve left: homing on the first step after take-off begins.
  ASSERT_TRUE(s.command(CommandKind::Start, 0).accepted);
  in.landed = false;
  in.energy_remaining_J = 4.9e4;
  in.t_s = 0.1;
  s.update(in);
  EXPECT_EQ(s.phase(), Phase::Homing);
}

}  // namespace
}  // namespace mcq::mission
