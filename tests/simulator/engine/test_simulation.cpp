// The simulation step without DDS: scan schedule, landed start, and contact
// with the surface reported as an event (never passed through silently).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "engine/simulation.hpp"

namespace {

using mcq::sim::Simulation;
using mcq::sim::SimulationConfig;

std::shared_ptr<const mcq::world::World> straightWorld() {
  return std::make_shared<const mcq::world::World>(
      mcq::world::World::fromYaml(std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml"));
}

TEST(Simulation, StartsLandedOnTheFloorAndScansEveryTwentySteps) {
  SimulationConfig cfg;
  Simulation sim(cfg, straightWorld());
  // Straight tube of radius 3 m around z = 0: the floor is near z = -3.
  EXPECT_NEAR(sim.truth().p_W.z(), -3.0 + cfg.landing_gear_height_m, 0.1);
  std::vector<std::uint64_t> scan_steps;
  for (int i = 0; i < 100; ++i) {
    if (sim.scanDue()) scan_steps.push_back(sim.step());
    sim.applyCommand({});
    sim.advance();
  }
  EXPECT_EQ(scan_steps, (std::vector<std::uint64_t>{0, 20, 40, 60, 80}));
  EXPECT_EQ(sim.collisions(), 0u);
  EXPECT_NEAR(sim.truth().p_W.z(), -3.0 + cfg.landing_gear_height_m, 0.1) << "rests on the floor";
  EXPECT_GT(sim.scan().size(), 25000u);
}

TEST(Simulation, FlyingIntoTheCeilingIsACollisionEvent) {
  SimulationConfig cfg;
  Simulation sim(cfg, straightWorld());
  std::array<double, 8> full;
  full.fill(400.0);  // far above hover (266 rad/s): climbs into the ceiling at z = +3
  std::vector<mcq::sim::SimEvent> events;
  for (int i = 0; i < 2000 && sim.collisions() == 0; ++i) {
    sim.applyCommand(full);
    sim.advance();
    for (auto& e : sim.takeEvents()) events.push_back(e);
  }
  ASSERT_GE(sim.collisions(), 1u);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().code, "collision");
  EXPECT_TRUE(events.front().error);
  // Detected while the sphere touches: the centre is within a bounding radius of the ceiling.
  EXPECT_GT(sim.truth().p_W.z(), 3.0 - cfg.vehicle.vehicle.bounding_radius_m - 0.2);
}

TEST(Simulation, NonFiniteCommandIsRejectedAndReported) {
  SimulationConfig cfg;
  Simulation sim(cfg, straightWorld());
  std::array<double, 8> bad{};
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sim.applyCommand(bad));
  EXPECT_EQ(sim.rejectedCommands(), 1u);
  const auto ev = sim.takeEvents();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].code, "command_rejected");
}

}  // namespace
