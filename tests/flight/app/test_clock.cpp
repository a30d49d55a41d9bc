// The flight process's clock: mission time from simulator ticks, which ticks
// it refuses, and when wall time may bound anything.
#include <gtest/gtest.h>

#include "app/clock.hpp"

using mcq::flight::Clock;
using mcq::flight::ClockSource;
using mcq::flight::SimTick;
using mcq::flight::SimulationClock;
using mcq::flight::SystemClock;

namespace {
SimTick tick(std::uint64_t step, long long t_ns, bool lockstep = true) { return SimTick{step, t_ns, lockstep}; }
}  // namespace

TEST(SimulationClock, UnknownUntilTheFirstTick) {
  SimulationClock c;
  EXPECT_FALSE(c.known());
  EXPECT_FALSE(c.now_s().has_value());
  EXPECT_FALSE(c.paced());
  EXPECT_EQ(c.capClock_s(), 0.0);
}

TEST(SimulationClock, FollowsTheTicks) {
  SimulationClock c;
  ASSERT_EQ(c.onSimTick(tick(0, 0)), "");
  EXPECT_TRUE(c.known());
  EXPECT_DOUBLE_EQ(*c.now_s(), 0.0);
  ASSERT_EQ(c.onSimTick(tick(1, 5'000'000)), "");
  ASSERT_EQ(c.onSimTick(tick(1, 5'000'000)), "");  // the simulator republishes a held step
  ASSERT_EQ(c.onSimTick(tick(200, 1'000'000'000)), "");
  EXPECT_DOUBLE_EQ(*c.now_s(), 1.0);
  EXPECT_EQ(c.step(), 200u);
}

TEST(SimulationClock, LockstepIsNotPacedRealTimeIs) {
  SimulationClock lock;
  ASSERT_EQ(lock.onSimTick(tick(0, 0, true)), "");
  EXPECT_FALSE(lock.paced());
  EXPECT_EQ(lock.capClock_s(), 0.0);  // no compute cap can fire in lockstep

  SimulationClock rt;
  ASSERT_EQ(rt.onSimTick(tick(0, 0, false)), "");
  EXPECT_TRUE(rt.paced());
  EXPECT_GT(rt.capClock_s(), 0.0);
}

TEST(SimulationClock, RefusesBadTicksAndKeepsItsTime) {
  SimulationClock c;
  ASSERT_EQ(c.onSimTick(tick(10, 50'000'000)), "");
  EXPECT_NE(c.onSimTick(tick(9, 60'000'000)).find("step goes backwards"), std::string::npos);
  EXPECT_NE(c.onSimTick(tick(11, 40'000'000)).find("time goes backwards"), std::string::npos);
  EXPECT_NE(c.onSimTick(tick(10, 55'000'000)).find("repeats with another time"), std::string::npos);
  EXPECT_NE(c.onSimTick(tick(11, 50'000'000)).find("stands still"), std::string::npos);
  EXPECT_NE(c.onSimTick(tick(11, 55'000'000, false)).find("switches to real time"), std::string::npos);
  EXPECT_NE(c.onSimTick(tick(11, -1)).find("negative"), std::string::npos);
  EXPECT_DOUBLE_EQ(*c.now_s(), 0.05);
  EXPECT_EQ(c.step(), 10u);
  EXPECT_FALSE(c.paced());
  ASSERT_EQ(c.onSimTick(tick(11, 55'000'000)), "");  // and goes on with good ones
  EXPECT_DOUBLE_EQ(*c.now_s(), 0.055);
}

TEST(SimulationClock, NegativeFirstTickLeavesItUnknown) {
  SimulationClock c;
  EXPECT_NE(c.onSimTick(tick(0, -5)), "");
  EXPECT_FALSE(c.known());
}

TEST(SystemClock, PacedKnownMonotonicAndRefusesSimulatorTicks) {
  SystemClock c;
  EXPECT_TRUE(c.known());
  EXPECT_TRUE(c.paced());
  const double a = *c.now_s();
  const double b = *c.now_s();
  EXPECT_GE(b, a);
  EXPECT_GT(a, 0.0);
  EXPECT_NE(c.onSimTick(tick(0, 0)), "");
}

TEST(Clock, SourceNames) {
  EXPECT_EQ(mcq::flight::clockSourceFromName("sim"), ClockSource::Simulation);
  EXPECT_EQ(mcq::flight::clockSourceFromName("system"), ClockSource::System);
  EXPECT_FALSE(mcq::flight::clockSourceFromName("gps").has_value());
  EXPECT_FALSE(mcq::flight::makeClock(ClockSource::Simulation)->known());
  EXPECT_TRUE(mcq::flight::makeClock(ClockSource::System)->known());
}
