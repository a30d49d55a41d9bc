// What the schedule answers at a given simulated time.
#include <gtest/gtest.h>

#include <stdexcept>

#include "faults/fault_schedule.hpp"

using mcq::sim::Fault;
using mcq::sim::FaultKind;
using mcq::sim::FaultSchedule;

namespace {
Fault dropout(double at, double dur) {
  Fault f;
  f.kind = FaultKind::LidarDropout;
  f.at_s = at;
  f.duration_s = dur;
  return f;
}
Fault rotor(int i, double k, double at) {
  Fault f;
  f.kind = FaultKind::RotorDegradation;
  f.rotor = i;
  f.speed_factor = k;
  f.at_s = at;
  return f;
}
Fault cells(double frac, double at) {
  Fault f;
  f.kind = FaultKind::BatteryCellLoss;
  f.capacity_fraction = frac;
  f.at_s = at;
  return f;
}
}  // namespace

TEST(FaultSchedule, LidarDropoutIsAHalfOpenWindow) {
  const FaultSchedule s({dropout(10.0, 2.0)});
  EXPECT_FALSE(s.lidarDropped(9.99));
  EXPECT_TRUE(s.lidarDropped(10.0));
  EXPECT_TRUE(s.lidarDropped(11.99));
  EXPECT_FALSE(s.lidarDropped(12.0));
}

TEST(FaultSchedule, StateDropoutIsAHalfOpenWindow) {
  Fault f = dropout(5.0, 1.0);
  f.kind = FaultKind::StateDropout;
  const FaultSchedule s({f});
  EXPECT_TRUE(s.hasStateDropout());
  EXPECT_FALSE(s.stateDropped(4.99));
  EXPECT_TRUE(s.stateDropped(5.0));
  EXPECT_FALSE(s.stateDropped(6.0));
  EXPECT_FALSE(s.lidarDropped(5.5)) << "the lidar is another fault";
  EXPECT_FALSE(FaultSchedule({dropout(5.0, 1.0)}).hasStateDropout());
}

TEST(FaultSchedule, RotorFactorsPerRotorAndCombined) {
  const FaultSchedule s({rotor(3, 0.9, 5.0), rotor(3, 0.5, 8.0), rotor(8, 0.8, 0.0)});
  auto k = s.rotorSpeedFactors(4.0);
  EXPECT_DOUBLE_EQ(k[2], 1.0);
  EXPECT_DOUBLE_EQ(k[7], 0.8);
  k = s.rotorSpeedFactors(9.0);
  EXPECT_DOUBLE_EQ(k[2], 0.45);
  for (int i : {0, 1, 3, 4, 5, 6}) EXPECT_DOUBLE_EQ(k[static_cast<std::size_t>(i)], 1.0);
}

TEST(FaultSchedule, CapacityLossesCompound) {
  const FaultSchedule s({cells(0.5, 10.0), cells(0.5, 20.0)});
  EXPECT_DOUBLE_EQ(s.capacityLostFraction(5.0), 0.0);
  EXPECT_DOUBLE_EQ(s.capacityLostFraction(10.0), 0.5);
  EXPECT_DOUBLE_EQ(s.capacityLostFraction(25.0), 0.75);
}

TEST(FaultSchedule, StartsAndEndsInAStep) {
  const FaultSchedule s({dropout(1.0, 0.5), cells(0.2, 1.0)});
  EXPECT_EQ(s.startingIn(0.995, 1.0).size(), 2u);
  EXPECT_TRUE(s.startingIn(1.0, 1.005).empty());
  ASSERT_EQ(s.endingIn(1.495, 1.5).size(), 1u) << "the cell loss never ends";
  EXPECT_EQ(s.endingIn(1.495, 1.5).front()->kind, FaultKind::LidarDropout);
}

TEST(FaultSchedule, RefusesBadValuesBuiltInCode) {
  EXPECT_THROW(FaultSchedule({rotor(0, 0.5, 1.0)}), std::invalid_argument);
  EXPECT_THROW(FaultSchedule({rotor(2, 0.0, 1.0)}), std::invalid_argument);
  EXPECT_THROW(FaultSchedule({dropout(-1.0, 1.0)}), std::invalid_argument);
  EXPECT_THROW(FaultSchedule({dropout(1.0, 0.0)}), std::invalid_argument);
  EXPECT_THROW(FaultSchedule({cells(1.0, 1.0)}), std::invalid_argument);
}

TEST(FaultSchedule, DescribesEachFault) {
  EXPECT_EQ(mcq::sim::describe(dropout(30.0, 3.0)), "lidar_dropout from 30.00 s for 3.00 s");
  EXPECT_EQ(mcq::sim::describe(rotor(3, 0.9, 20.0)),
            "rotor_degradation: rotor 3 at 90 % of its commanded speed from 20.00 s to the end of the run");
  EXPECT_EQ(mcq::sim::describe(cells(0.25, 60.0)), "battery_cell_loss: 25 % of the capacity lost at 60.00 s");
}
