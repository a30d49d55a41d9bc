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

// The straight test tube (smooth, radius 3 m) with the start moved sideways
// onto the curved floor: at y = 1.3 m the floor slopes 26 deg, at 2.2 m 47 deg.
std::shared_ptr<const mcq::world::World> tubeStartingAt(double y_m) {
  auto spec = mcq::world::parseWorldYaml(
      "name: side\nseed: 1\nroughness: 0.0\nboulders: 0\n"
      "nodes:\n  - {id: skylight, pos: [0, 0, 0]}\n  - {id: end, pos: [40, 0, 0]}\n"
      "tubes:\n  - {from: skylight, to: end, radius: [3.0, 3.0]}\nskylight: skylight\n"
      "start: {pos: [10, " + std::to_string(y_m) + ", 0], yaw: 0}\n");
  return std::make_shared<const mcq::world::World>(mcq::world::World::fromSpec(spec));
}

// Take-off straight up, a short climb, then a gentle descent back onto the
// floor; returns the collision events.
std::uint64_t hopOn(const std::shared_ptr<const mcq::world::World>& world) {
  SimulationConfig cfg;
  Simulation sim(cfg, world);
  std::array<double, 8> cmd;
  const double hover = cfg.vehicle.vehicle.hoverOmega_rad_s();
  for (int i = 0; i < 1400; ++i) {
    cmd.fill(i < 400 ? 1.04 * hover : 0.985 * hover);  // 2 s up, then down at < 1 m/s
    sim.applyCommand(cmd);
    sim.advance();
  }
  return sim.collisions();
}

// Landing gear on a sloped floor is touchdown, not a collision; a surface
// beside the vehicle (more than 45 deg off straight down) is one.
TEST(Simulation, TouchdownOnASlopeIsNotACollisionButASteepWallIs) {
  EXPECT_EQ(hopOn(tubeStartingAt(1.3)), 0u) << "26 deg floor: within the touchdown cone";
  EXPECT_GE(hopOn(tubeStartingAt(2.2)), 1u) << "47 deg: the tube wall is beside the vehicle";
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

// ---- test-bench faults ------------------------------------------------------

namespace {
mcq::sim::Fault makeFault(mcq::sim::FaultKind kind, double at_s) {
  mcq::sim::Fault f;
  f.kind = kind;
  f.at_s = at_s;
  return f;
}
}  // namespace

TEST(SimulationFaults, LidarDropoutTakesNoScansAndSaysSo) {
  SimulationConfig cfg;
  auto f = makeFault(mcq::sim::FaultKind::LidarDropout, 0.2);
  f.duration_s = 0.3;
  cfg.faults = mcq::sim::FaultSchedule({f});
  Simulation sim(cfg, straightWorld());
  std::vector<std::uint64_t> scan_steps;
  std::vector<std::string> codes;
  std::vector<std::uint32_t> seqs;
  for (int i = 0; i < 140; ++i) {
    if (sim.scanDue()) {
      scan_steps.push_back(sim.step());
      seqs.push_back(sim.scanSeq());
    }
    for (auto& e : sim.takeEvents()) codes.push_back(e.code);
    sim.applyCommand({});
    sim.advance();
  }
  // 20 steps a scan (5 ms steps): 0.2-0.5 s is steps 40-99.
  EXPECT_EQ(scan_steps, (std::vector<std::uint64_t>{0, 20, 100, 120}));
  EXPECT_EQ(seqs, (std::vector<std::uint32_t>{1, 2, 3, 4})) << "no sequence number is skipped";
  EXPECT_EQ(codes, (std::vector<std::string>{"fault_start", "fault_end"}));
}

TEST(SimulationFaults, StateDropoutHoldsTheEstimateBack) {
  SimulationConfig cfg;
  auto f = makeFault(mcq::sim::FaultKind::StateDropout, 0.1025);  // off the step grid: no rounding at the edges
  f.duration_s = 0.05;
  cfg.faults = mcq::sim::FaultSchedule({f});
  Simulation sim(cfg, straightWorld());
  std::vector<std::uint64_t> missing;
  for (int i = 0; i < 40; ++i) {
    if (!sim.estimateAvailable()) missing.push_back(sim.step());
    sim.applyCommand({});
    sim.advance();
  }
  EXPECT_EQ(missing, (std::vector<std::uint64_t>{21, 22, 23, 24, 25, 26, 27, 28, 29, 30}));
}

TEST(SimulationFaults, ImuFailureSendsNanSamplesForItsSpanOnly) {
  SimulationConfig cfg;
  auto f = makeFault(mcq::sim::FaultKind::ImuFailure, 0.1025);
  f.duration_s = 0.05;
  cfg.faults = mcq::sim::FaultSchedule({f});
  Simulation sim(cfg, straightWorld());
  std::vector<std::uint64_t> failed;
  for (int i = 0; i < 40; ++i) {
    const auto& m = sim.imu();
    const bool nan = !m.f_B.allFinite() && !m.w_B.allFinite() && !m.q_WB.coeffs().allFinite();
    const bool finite = m.f_B.allFinite() && m.w_B.allFinite() && m.q_WB.coeffs().allFinite();
    EXPECT_TRUE(nan || finite) << "a sample is wholly failed or wholly valid, step " << sim.step();
    if (nan) failed.push_back(sim.step());
    EXPECT_TRUE(sim.estimateAvailable()) << "the navigation estimate is not affected";
    sim.applyCommand({});
    sim.advance();
  }
  EXPECT_EQ(failed, (std::vector<std::uint64_t>{21, 22, 23, 24, 25, 26, 27, 28, 29, 30}));
}

// The IMU sample is there every step, through a state dropout too, and with
// the noise off its specific force is the true one: adding (q f + g) dt to the
// velocity step by step gives the true velocity back, on the floor (the floor
// holds the vehicle up: f = +g) and in a climb.
TEST(SimulationImu, SpecificForceIntegratesToTheTrueVelocity) {
  SimulationConfig cfg;
  cfg.estimator = {0, 0, 0, 0, 1};
  cfg.imu.accel_bias_std_m_s2 = 0.0;
  cfg.imu.accel_std_m_s2 = 0.0;
  auto f = makeFault(mcq::sim::FaultKind::StateDropout, 0.5);
  f.duration_s = 1.0;
  cfg.faults = mcq::sim::FaultSchedule({f});
  Simulation sim(cfg, straightWorld());
  const double g = cfg.vehicle.vehicle.atmosphere.g_m_s2;
  EXPECT_LT((sim.imu().f_B - Eigen::Vector3d(0, 0, g)).norm(), 1e-9) << "landed: the floor carries the weight";
  std::array<double, 8> cmd;
  cmd.fill(0.0);
  Eigen::Vector3d v = sim.truth().v_W;
  double max_err = 0.0;
  int dropped = 0;
  for (int i = 0; i < 300; ++i) {
    if (i == 20) cmd.fill(1.06 * cfg.vehicle.vehicle.hoverOmega_rad_s());
    sim.applyCommand(cmd);
    sim.advance();
    if (!sim.estimateAvailable()) ++dropped;
    const auto& m = sim.imu();
    v += (m.q_WB * m.f_B + Eigen::Vector3d(0, 0, -g)) * cfg.dt_s;
    max_err = std::max(max_err, (v - sim.truth().v_W).norm());
  }
  EXPECT_EQ(dropped, 200);
  EXPECT_GT(sim.truth().v_W.z(), 0.2) << "the vehicle climbed: the test saw acceleration";
  EXPECT_LT(max_err, 1e-9);
}

TEST(SimulationFaults, DegradedRotorReachesItsFractionOfTheCommand) {
  SimulationConfig cfg;
  auto f = makeFault(mcq::sim::FaultKind::RotorDegradation, 0.5);
  f.rotor = 3;
  f.speed_factor = 0.5;
  cfg.faults = mcq::sim::FaultSchedule({f});
  Simulation sim(cfg, straightWorld());
  std::array<double, 8> cmd;
  cmd.fill(200.0);  // below hover: stays on the floor
  for (int i = 0; i < 100; ++i) {  // 0.5 s healthy
    sim.applyCommand(cmd);
    sim.advance();
  }
  const double before = sim.truth().omega_rad_s[2];
  EXPECT_GT(before, 150.0);
  sim.applyCommand(cmd);  // held command: the fault acts without a new one
  for (int i = 0; i < 300; ++i) sim.advance();
  EXPECT_NEAR(sim.truth().omega_rad_s[2], 100.0, 5.0);
  EXPECT_NEAR(sim.truth().omega_rad_s[0], 200.0, 5.0) << "the other rotors are untouched";
}

TEST(SimulationFaults, BatteryCellLossShrinksThePackAndItDrainsFaster) {
  auto run = [](bool fault) {
    SimulationConfig cfg;
    if (fault) {
      auto f = makeFault(mcq::sim::FaultKind::BatteryCellLoss, 0.5);
      f.capacity_fraction = 0.5;
      cfg.faults = mcq::sim::FaultSchedule({f});
    }
    Simulation sim(cfg, straightWorld());
    std::array<double, 8> cmd;
    cmd.fill(200.0);
    std::vector<mcq::dynamics::EnergyState> e;
    for (int i = 0; i <= 400; ++i) {
      if (i == 99 || i == 101 || i == 400) e.push_back(sim.energy());
      sim.applyCommand(cmd);
      sim.advance();
    }
    return e;
  };
  const auto healthy = run(false), faulty = run(true);
  EXPECT_DOUBLE_EQ(faulty[0].battery_capacity_J, healthy[0].battery_capacity_J);
  EXPECT_NEAR(faulty[1].battery_capacity_J, 0.5 * healthy[1].battery_capacity_J, 1e-6);
  EXPECT_NEAR(faulty[1].soc, healthy[1].soc, 1e-4) << "the cells left keep their charge at that instant";
  const double drop_healthy = healthy[1].soc - healthy[2].soc;
  const double drop_faulty = faulty[1].soc - faulty[2].soc;
  ASSERT_GT(drop_healthy, 0.0);
  EXPECT_NEAR(drop_faulty / drop_healthy, 2.0, 0.02) << "half the pack drains twice as fast";
  EXPECT_DOUBLE_EQ(faulty[2].energy_used_J, healthy[2].energy_used_J) << "the vehicle draws the same power";
}
