#include <cmath>

#include <gtest/gtest.h>

#include "mission/energy.hpp"

namespace mcq::mission {
namespace {

TEST(Energy, KnownAnswer) {
  EnergyModelConfig c;
  c.return_speed_m_s = 0.8;
  c.margin_frac = 0.25;
  c.landing_time_s = 10.0;
  c.turn_time_s = 5.0;
  // 400 W, 100 m at 0.8 m/s = 125 s -> 50 kJ, *1.25 = 62.5 kJ, + 2 kJ turn + 4 kJ landing.
  EXPECT_NEAR(energyToHome_J(100.0, 400.0, c), 68500.0, 1e-6);
  EXPECT_NEAR(energyPerMetre_J_m(400.0, c), 625.0, 1e-9);
  EXPECT_NEAR(energyToHome_J(0.0, 400.0, c), 6000.0, 1e-9);
}

TEST(Energy, StatedDefaults) {
  const EnergyModelConfig c;
  EXPECT_DOUBLE_EQ(c.margin_frac, 0.15);
  EXPECT_DOUBLE_EQ(c.landing_time_s, 10.0);
  EXPECT_DOUBLE_EQ(c.turn_time_s, 6.5);
}

TEST(Energy, BadInputMeansCannotMakeIt) {
  EXPECT_TRUE(std::isinf(energyToHome_J(-1.0, 400.0)));
  EXPECT_TRUE(std::isinf(energyToHome_J(NAN, 400.0)));
  EXPECT_TRUE(std::isinf(energyToHome_J(10.0, -5.0)));
  EnergyModelConfig c;
  c.return_speed_m_s = 0.0;
  EXPECT_TRUE(std::isinf(energyToHome_J(10.0, 400.0, c)));
  c.return_speed_m_s = NAN;
  EXPECT_TRUE(std::isinf(energyToHome_J(10.0, 400.0, c)));
  ReturnEnergyEstimator e;
  EXPECT_TRUE(std::isinf(e.energyToHome_J(10.0)));  // no power sample yet
}

// The demo's cruise (the demo's flight_log.csv, docs/performance.md
// "Missions"): about 205 W on average with spikes to 340 W in climbs and yaw
// manoeuvres, 0.79 m/s along the path at a 0.8 m/s plan. A synthetic flight of
// those figures: 200 W base, a 2 s spike to 340 W every 30 s, at 0.79 m/s.
struct Cruise {
  double power(double t) const { return std::fmod(t, 30.0) >= 28.0 ? 340.0 : 200.0; }
  double mean_power_W = 200.0 + 140.0 * 2.0 / 30.0;  // 209.3 W
  double speed_m_s = 0.79;
};

TEST(ReturnEnergy, LowPassedPowerIgnoresASpike) {
  ReturnEnergyEstimator e;
  e.setPlanSpeed(0.8);
  const Cruise c;
  double at_spike_end = 0.0;
  for (int i = 0; i <= 20 * 300; ++i) {  // 300 s at 20 Hz
    const double t = i * 0.05;
    e.update(t, c.power(t), c.speed_m_s, true);
    if (std::fabs(t - 299.95) < 1e-9) at_spike_end = e.power_W();
  }
  // The instantaneous sample at the spike's end is 340 W; the average the way
  // home is priced at stays within 6 % of the true mean.
  EXPECT_NEAR(at_spike_end, c.mean_power_W, 0.06 * c.mean_power_W);
  EXPECT_NEAR(e.returnSpeed_m_s(), 0.79, 1e-6);
}

TEST(ReturnEnergy, EstimateAgainstTheCostOfTheWayHome) {
  // The way home of the demo: 189.6 m of planned path (the planner's length at
  // the trigger). What it costs at the cruise's true mean power and speed,
  // against what the estimator says after 300 s of that cruise: above the
  // cost (it must never strand), by the stated 15 % margin and the 16.5 s of
  // turn and landing (7 % here), not 2x.
  ReturnEnergyEstimator e;
  e.setPlanSpeed(0.8);
  const Cruise c;
  for (int i = 0; i <= 20 * 300; ++i) e.update(i * 0.05, c.power(i * 0.05), c.speed_m_s, true);
  const double L = 189.6;
  const double cost_J = c.mean_power_W * L / c.speed_m_s;
  const double est_J = e.energyToHome_J(L);
  EXPECT_GT(est_J, 1.05 * cost_J);
  EXPECT_LT(est_J, 1.3 * cost_J);
  // The old model priced it at the instantaneous 340 W, 0.8 m/s, 30 % margin
  // and 15 s landing: 2.1x.
  EnergyModelConfig old;
  old.return_speed_m_s = 0.8;
  old.margin_frac = 0.3;
  old.landing_time_s = 15.0;
  old.turn_time_s = 0.0;
  EXPECT_GT(energyToHome_J(L, 340.0, old), 2.0 * cost_J);
}

TEST(ReturnEnergy, SpeedFromPathFollowingOnlyAndBounded) {
  ReturnEnergyEstimator e;
  e.setPlanSpeed(1.0);
  EXPECT_DOUBLE_EQ(e.returnSpeed_m_s(), 0.85);  // before any path: 0.85 x plan speed
  for (int i = 0; i <= 2000; ++i) e.update(i * 0.05, 200.0, 0.9, true);
  EXPECT_NEAR(e.returnSpeed_m_s(), 0.9, 1e-6);
  // Holding still (not following) does not drag the speed down ...
  for (int i = 2001; i <= 4000; ++i) e.update(i * 0.05, 200.0, 0.0, false);
  EXPECT_NEAR(e.returnSpeed_m_s(), 0.9, 1e-6);
  // ... a slow path does, down to half the plan speed at most ...
  for (int i = 4001; i <= 8000; ++i) e.update(i * 0.05, 200.0, 0.1, true);
  EXPECT_DOUBLE_EQ(e.returnSpeed_m_s(), 0.5);
  // ... and it never exceeds the plan's limit.
  for (int i = 8001; i <= 12000; ++i) e.update(i * 0.05, 200.0, 2.0, true);
  EXPECT_DOUBLE_EQ(e.returnSpeed_m_s(), 1.0);
  EXPECT_DOUBLE_EQ(e.model().return_speed_m_s, 1.0);
  EXPECT_DOUBLE_EQ(e.model().margin_frac, 0.15);
}

TEST(ReturnEnergy, AStartAtIdlePowerDoesNotDragTheAverage) {
  // Take-off: the first sample is the 10 W of avionics before the rotors spin
  // up; 15 s later the average must be the ~200 W flown since (a plain
  // low-pass started at 10 W said 118 W in the battery-cell-loss scenario,
  // and the way home cost more than estimated).
  ReturnEnergyEstimator e;
  e.update(0.0, 10.0, 0.0, false);
  EXPECT_LT(e.power_W(), 0.0);  // one sample stands for no time yet
  for (int i = 1; i <= 3000; ++i) e.update(i * 0.005, 200.0, 0.8, true);
  EXPECT_NEAR(e.power_W(), 200.0, 0.5);
  TimeAverage a(20.0);
  a.add(10.0, 0.005);
  a.add(200.0, 15.0);
  EXPECT_NEAR(a.value(), 200.0, 0.1);
  a.add(400.0, 20.0);  // then weighted by time with the 20 s time constant
  const double w_old = std::exp(-1.0) * (1.0 - std::exp(-15.0 / 20.0)), w_new = 1.0 - std::exp(-1.0);
  EXPECT_NEAR(a.value(), (200.0 * w_old + 400.0 * w_new) / (w_old + w_new), 1.0);
}

TEST(ReturnEnergy, BadSamplesAreSkipped) {
  ReturnEnergyEstimator e;
  e.setPlanSpeed(0.8);
  e.update(-0.05, 200.0, 0.8, true);
  e.update(0.0, 200.0, 0.8, true);
  e.update(0.05, NAN, NAN, true);
  e.update(0.1, -5.0, -1.0, true);
  e.update(NAN, 900.0, 3.0, true);
  EXPECT_DOUBLE_EQ(e.power_W(), 200.0);
  EXPECT_DOUBLE_EQ(e.returnSpeed_m_s(), 0.8);
  e.setPlanSpeed(-1.0);  // ignored
  e.setPlanSpeed(NAN);
  EXPECT_DOUBLE_EQ(e.returnSpeed_m_s(), 0.8);
}

}  // namespace
}  // namespace mcq::mission
