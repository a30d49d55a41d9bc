// The onboard layer without DDS: steps on IMU samples and fixes, the IMU-loss
// fallback and the estimate-loss failsafe through the EstimateSource, the
// exploration latency rule, and the same outputs with the job inline or on
// the flight process's worker thread.
#include <gtest/gtest.h>

#include <algorithm>

#include "app/exploration_worker.hpp"
#include "onboard_harness.hpp"

namespace {

using mcq::mission::Phase;
using mcq::onboard::InlineJobRunner;
using mcq::testing::OnboardBench;

double maxOf(const mcq::onboard::Rotors& w) { return *std::max_element(w.begin(), w.end()); }
double minOf(const mcq::onboard::Rotors& w) { return *std::min_element(w.begin(), w.end()); }
double meanOf(const mcq::onboard::Rotors& w) {
  double s = 0.0;
  for (double x : w) s += x;
  return s / static_cast<double>(w.size());
}

TEST(Onboard, RotorsStayOffUntilTheStartThenTheVehicleTakesOffAndExplores) {
  InlineJobRunner runner;
  OnboardBench bench(runner);
  bench.fly(0.0, 0.1);
  EXPECT_EQ(maxOf(bench.out.commands.back().omega), 0.0) << "Idle: rotors off";
  EXPECT_EQ(bench.out.commands.back().step, 19u) << "each command answers its step";
  bench.takeOff();
  EXPECT_GT(meanOf(bench.out.commands.back().omega), 0.5 * bench.hover_rad_s()) << "flying";
  ASSERT_NE(bench.out.find("command_accepted"), nullptr);
  ASSERT_NE(bench.out.find("phase"), nullptr);
  EXPECT_EQ(bench.out.find("phase")->text.rfind("idle -> takeoff", 0), 0u) << bench.out.find("phase")->text;
  // Status at 2 Hz of simulated time: 1 s, two or three of them.
  EXPECT_GE(bench.out.statuses.size(), 2u);
  EXPECT_LE(bench.out.statuses.size(), 3u);
}

// A scan stamped t is mapped by a job whose result takes effect at t + 0.1 s.
TEST(Onboard, AScanResultTakesEffectAtItsStampPlusTheLatency) {
  InlineJobRunner runner;
  OnboardBench bench(runner);
  bench.scans = false;
  bench.fly(0.0, 0.5);
  bench.onboard().onScan(mcq::testing::tubeScanAt(0.5, bench.p_W));
  bench.fly(0.5, 0.595);
  EXPECT_EQ(bench.onboard().status().explored_volume_m3, 0.0) << "mapped already, not in effect before 0.6 s";
  bench.fly(0.595, 0.605);
  EXPECT_GT(bench.onboard().status().explored_volume_m3, 10.0) << "in effect at 0.6 s";
}

// Without IMU samples but with fixes: flown on the predicted attitude (the
// supervisor's failsafe holds, then lands); without fixes too: the
// last-resort descent; the IMU back: measured again.
TEST(Onboard, ImuLossFliesOnThePredictedAttitudeThenDescendsOpenLoopWithoutFixes) {
  InlineJobRunner runner;
  OnboardBench bench(runner);
  bench.takeOff();
  bench.fly(1.0, 2.0);
  bench.imu = false;
  bench.fly(2.0, 2.25);
  EXPECT_TRUE(bench.onboard().status().estimate.attitude_predicted);
  EXPECT_EQ(bench.out.count("imu_lost"), 0u) << "not lost before 0.3 s";
  const auto flown = bench.out.commands.back().omega;
  EXPECT_GT(meanOf(flown), 0.5 * bench.hover_rad_s()) << "the controller still flies";
  EXPECT_GT(maxOf(flown) - minOf(flown), 1e-6) << "closed loop, not the open-loop descent";
  bench.fly(2.25, 2.6);
  ASSERT_EQ(bench.out.count("imu_lost"), 1u);
  EXPECT_NE(bench.out.find("imu_lost")->text.find("predicted"), std::string::npos);
  EXPECT_TRUE(bench.out.find("imu_lost")->warning);
  EXPECT_EQ(bench.onboard().phase(), Phase::Failsafe) << "estimate not measured for 0.5 s";

  bench.fixes = false;
  bench.fly(2.6, 2.8);
  const auto descent = bench.out.commands.back().omega;
  EXPECT_DOUBLE_EQ(minOf(descent), maxOf(descent)) << "open loop: every rotor alike";
  EXPECT_NEAR(descent[0], 0.97 * bench.hover_rad_s(), 1e-9);

  bench.fixes = true;
  bench.imu = true;
  bench.fly(2.8, 2.9);
  EXPECT_EQ(bench.out.count("imu_restored"), 1u);
  EXPECT_FALSE(bench.onboard().status().estimate.attitude_predicted);
}

// Without fixes the IMU dead-reckons; the supervisor's failsafe holds after
// 0.5 s; the fix back is reported with the dead-reckoning error.
TEST(Onboard, EstimateLossDeadReckonsIntoTheFailsafeAndIsRestoredWithTheFix) {
  InlineJobRunner runner;
  OnboardBench bench(runner);
  bench.takeOff();
  bench.fly(1.0, 2.0);
  bench.fixes = false;
  bench.fly(2.0, 2.3);
  ASSERT_EQ(bench.out.count("estimate_lost"), 1u);
  EXPECT_TRUE(bench.onboard().status().estimate.dead_reckoned);
  EXPECT_EQ(bench.onboard().phase(), Phase::Explore) << "shorter than 0.5 s";
  bench.fly(2.3, 2.7);
  EXPECT_EQ(bench.onboard().phase(), Phase::Failsafe);
  EXPECT_GT(meanOf(bench.out.commands.back().omega), 0.5 * bench.hover_rad_s()) << "holding, closed loop";
  bench.fixes = true;
  bench.fly(2.7, 2.8);
  ASSERT_EQ(bench.out.count("estimate_restored"), 1u);
  EXPECT_NE(bench.out.find("estimate_restored")->text.find("dead-reckoning error"), std::string::npos);
  EXPECT_FALSE(bench.onboard().status().estimate.dead_reckoned);
}

// The determinism rule: the worker thread changes how long a step waits,
// never what is flown.
TEST(Onboard, TheWorkerThreadFliesExactlyWhatTheInlineRunnerFlies) {
  InlineJobRunner inline_runner;
  mcq::flight::ThreadJobRunner thread_runner;
  OnboardBench a(inline_runner), b(thread_runner);
  for (auto* bench : {&a, &b}) {
    bench->takeOff();
    bench->fly(1.0, 3.0);
  }
  ASSERT_EQ(a.out.commands.size(), b.out.commands.size());
  for (std::size_t i = 0; i < a.out.commands.size(); ++i) ASSERT_EQ(a.out.commands[i].omega, b.out.commands[i].omega) << i;
  ASSERT_EQ(a.out.events.size(), b.out.events.size());
  EXPECT_GT(a.onboard().status().explored_volume_m3, 10.0);
  EXPECT_EQ(a.onboard().status().explored_volume_m3, b.onboard().status().explored_volume_m3);
}

// The ground link: heartbeats echo the statuses; when they stop the loss is
// an event lost_after_s later, with home_on_loss the vehicle turns home
// home_after_s after it; heartbeats back are the reconnection event.
TEST(Onboard, AGroundLinkLossIsAnEventAndTurnsTheVehicleHomeWhenSoTuned) {
  InlineJobRunner runner;
  mcq::onboard::OnboardConfig c;
  c.ground_link.lost_after_s = 1.0;
  c.ground_link.home_on_loss = true;
  c.ground_link.home_after_s = 0.5;
  OnboardBench bench(runner, c);
  bench.onboard().onGroundHeartbeat(0.05);  // heard before the start
  bench.takeOff();                          // started at 0.1 s: armed
  ASSERT_TRUE(bench.onboard().groundLink().armed());
  for (double t = 1.0; t < 2.0; t += 0.1) {
    bench.onboard().onGroundHeartbeat(bench.out.statuses.back().t_s);
    bench.fly(t, t + 0.1);
  }
  EXPECT_EQ(bench.out.count("ground_link_lost"), 0u) << "echoed: not lost";
  const double last_echo = bench.out.statuses.back().t_s;
  bench.onboard().onGroundHeartbeat(last_echo);  // the last one: the ground goes silent
  EXPECT_FALSE(bench.onboard().groundLinkLossDue(last_echo + 1.0));
  EXPECT_TRUE(bench.onboard().groundLinkLossDue(last_echo + 1.01));
  bench.fly(2.0, last_echo + 1.2);
  ASSERT_EQ(bench.out.count("ground_link_lost"), 1u);
  EXPECT_TRUE(bench.out.find("ground_link_lost")->warning);
  EXPECT_NEAR(bench.out.find("ground_link_lost")->t_s, last_echo + 1.005, 1e-9);
  EXPECT_EQ(bench.onboard().phase(), Phase::Explore) << "home only after home_after_s";
  bench.fly(last_echo + 1.2, last_echo + 1.6);
  ASSERT_EQ(bench.out.count("ground_link_home"), 1u);
  EXPECT_NE(bench.out.find("ground_link_home")->text.find("home accepted"), std::string::npos);
  // The bench's vehicle never left home: homing ends in the landing at once.
  const auto homeward = [&] { return bench.onboard().phase() == Phase::Homing || bench.onboard().phase() == Phase::Landing; };
  EXPECT_TRUE(homeward()) << bench.out.find("ground_link_home")->text;
  bench.onboard().onGroundHeartbeat(bench.out.statuses.back().t_s);
  bench.fly(last_echo + 1.6, last_echo + 1.7);
  EXPECT_EQ(bench.out.count("ground_link_restored"), 1u);
  EXPECT_TRUE(homeward()) << "a link back does not undo the turn home";
}

TEST(Onboard, AFlightThatNeverHeardTheGroundIsNotWatched) {
  InlineJobRunner runner;
  OnboardBench bench(runner);
  bench.takeOff();
  bench.fly(1.0, 8.0);
  EXPECT_FALSE(bench.onboard().groundLink().armed());
  EXPECT_EQ(bench.out.count("ground_link_lost"), 0u);
}

}  // namespace
