// mcq_sim as a separate process, driven over real Fast DDS by a minimal
// flight-stack stand-in that speaks the lockstep protocol
// (docs/interfaces.md): scans, states, battery and lockstep are checked.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "../child_process.hpp"
#include "../test_domain.hpp"
#include "dds/node.hpp"
#include "mcq_commonPubSubTypes.h"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"

namespace {

namespace dds = mcq::dds;
namespace msg = mcq::msg;
namespace testing = mcq::testing;
namespace topics = dds::topics;

int testDomain(int) { return testing::reserveTestDomain(100, 199); }

struct FlightRecord {
  std::vector<std::uint64_t> steps;
  std::vector<long long> stamps_ns;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::uint32_t> scan_seqs;
  std::vector<std::size_t> scan_sizes;
  std::vector<std::uint64_t> scan_steps;
  std::size_t battery_samples = 0;
  double last_soc = 1.0;
  int sim_exit = -99;
  bool ended_cleanly = false;
};

// Flies `duration` s of `world` in lockstep: rotors at `omega` after `lift_s`.
// `sim_args`: more options of mcq_sim; `before_peer(log)`: run once the
// simulator is started and before the stand-in joins the domain.
FlightRecord fly(const std::string& world, double duration, std::uint64_t seed, int domain, double omega,
        const std::string& tag, const std::vector<std::string>& sim_args = {},
        const std::function<void(const std::string&)>& before_peer = {}) {
  FlightRecord run;
  const std::string log = std::filesystem::temp_directory_path() / ("mcq_sim_test_" + tag + ".log");
  std::vector<std::string> args{MCQ_SIM_BIN, "--world", std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/" + world,
                                "--duration", std::to_string(duration), "--seed", std::to_string(seed), "--domain",
                                std::to_string(domain), "--peer-timeout", "60", "--stall-timeout", "30"};
  args.insert(args.end(), sim_args.begin(), sim_args.end());
  testing::ChildProcess sim(args, log);
  if (before_peer) before_peer(log);
  dds::Node node("test_peer", domain, dds::topology::Process::Flight);
  auto clock_r = node.reader(topics::kClock);
  auto state_r = node.reader(topics::kVehicleState);
  auto scan_r = node.reader(topics::kLidarLockstep);
  auto battery_r = node.reader(topics::kBattery);
  auto cmd_w = node.writer(topics::kActuators);
  msg::SimClock clock;
  msg::VehicleState state;
  msg::LidarScan scan;
  msg::BatteryState battery;
  bool have_clock = false, have_state = false;
  std::uint64_t state_step = 0;
  std::uint32_t last_scan = 0;
  std::uint64_t answered = ~0ull;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    node.wait(std::chrono::milliseconds(50));
    // Read first, then look at the process: the simulator's last samples (the
    // clock saying it stopped) are acknowledged before it exits, so they are
    // already here when it is gone.
    const bool sim_alive = sim.running();
    msg::SimClock c;
    while (clock_r.take(c)) {
      clock = c;
      have_clock = true;
    }
    while (state_r.take(state)) {
      if (!run.steps.empty() && state.step() == run.steps.back()) continue;  // repeat of step 0
      run.steps.push_back(state.step());
      run.stamps_ns.push_back(state.stamp().t_ns());
      run.positions.emplace_back(state.p_W().x(), state.p_W().y(), state.p_W().z());
      state_step = state.step();
      have_state = true;
    }
    while (scan_r.take(scan)) {
      if (scan.seq() == last_scan) continue;
      last_scan = scan.seq();
      run.scan_seqs.push_back(scan.seq());
      run.scan_sizes.push_back(scan.points().size());
      run.scan_steps.push_back(static_cast<std::uint64_t>(scan.stamp().t_ns() / 5000000));
    }
    while (battery_r.take(battery)) {
      ++run.battery_samples;
      run.last_soc = battery.soc();
    }
    if (have_clock && !clock.running()) {
      run.ended_cleanly = true;
      break;
    }
    if (!sim_alive) break;  // it failed to start or died: the checks below say so
    if (have_clock && have_state && clock.step() == state_step && state_step != answered &&
        last_scan >= clock.scan_seq()) {
      msg::ActuatorCommand cmd;
      cmd.step(state_step);
      cmd.stamp(state.stamp());
      for (auto& w : cmd.omega_rad_s()) w = omega;
      cmd_w.write(cmd);
      answered = state_step;
    }
  }
  run.sim_exit = sim.wait(std::chrono::seconds(30));
  return run;
}

TEST(SimDds, LockstepDeliversEveryStepStateAndScan) {
  const FlightRecord r = fly("straight.yaml", 1.0, 3, testDomain(0), 0.0, "lockstep");
  EXPECT_TRUE(r.ended_cleanly);
  EXPECT_EQ(r.sim_exit, 0);
  // 1 s at 200 Hz: steps 0..199, each exactly once and in order.
  ASSERT_EQ(r.steps.size(), 200u);
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    EXPECT_EQ(r.steps[i], i);
    EXPECT_EQ(r.stamps_ns[i], static_cast<long long>(i) * 5000000);
  }
  // 10 Hz scans: every 20th step, numbered 1..10, whole (a VLP-16 sweep
  // inside a closed tube: nearly all 28,800 rays hit).
  ASSERT_EQ(r.scan_seqs.size(), 10u);
  for (std::size_t i = 0; i < r.scan_seqs.size(); ++i) {
    EXPECT_EQ(r.scan_seqs[i], i + 1);
    EXPECT_EQ(r.scan_steps[i], 20 * i);
    EXPECT_GT(r.scan_sizes[i], 25000u);
    EXPECT_LE(r.scan_sizes[i], 28800u);
  }
  EXPECT_GE(r.battery_samples, 9u);
  EXPECT_LE(r.last_soc, 1.0);
}

TEST(SimDds, SameSeedSameRunDifferentSeedDifferentNoise) {
  // Rotors at 300 rad/s (above hover): the vehicle lifts off, so the state moves.
  const FlightRecord a = fly("straight.yaml", 0.5, 11, testDomain(1), 300.0, "seed_a");
  const FlightRecord b = fly("straight.yaml", 0.5, 11, testDomain(2), 300.0, "seed_b");
  const FlightRecord c = fly("straight.yaml", 0.5, 12, testDomain(3), 300.0, "seed_c");
  ASSERT_EQ(a.positions.size(), 100u);
  ASSERT_EQ(b.positions.size(), a.positions.size());
  ASSERT_EQ(c.positions.size(), a.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) EXPECT_EQ(a.positions[i], b.positions[i]) << "step " << i;
  EXPECT_GT(a.positions.back().z() - a.positions.front().z(), 0.05) << "the vehicle should climb";
  bool any_diff = false;
  for (std::size_t i = 0; i < a.positions.size(); ++i) any_diff |= (a.positions[i] != c.positions[i]);
  EXPECT_TRUE(any_diff) << "another seed must give other estimator noise";
}

TEST(SimDds, TruthExportWritesAFileAndExitsZero) {
  const std::string out = std::filesystem::temp_directory_path() / ("mcq_truth_" + std::to_string(::getpid()) + ".bt");
  testing::ChildProcess p({MCQ_SIM_BIN, "--world", std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml",
                           "--export-truth", out, "--resolution", "0.4"},
                          out + ".log");
  EXPECT_EQ(p.wait(std::chrono::seconds(60)), 0);
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_GT(std::filesystem::file_size(out), 1000u);
}

TEST(SimDds, BadWorldIsRejectedWithTheFieldNamed) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string world = dir / ("mcq_bad_world_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream f(world);
    f << "name: bad\nseed: 1\nroughness: 0\nboulders: 0\nnodes:\n  - {id: a, pos: [0,0,0]}\n"
         "  - {id: b, pos: [10,0,0]}\ntubes:\n  - {from: a, to: nowhere, radius: [3, 3]}\n"
         "skylight: a\nstart: {pos: [1,0,0], yaw: 0}\n";
  }
  const std::string log = world + ".log";
  testing::ChildProcess p({MCQ_SIM_BIN, "--world", world, "--duration", "1"}, log);
  EXPECT_NE(p.wait(std::chrono::seconds(30)), 0);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("nowhere"), std::string::npos) << text;
}

}  // namespace

// A simulator that no flight stack matched for --rejoin-after joins the
// domain again (dds::Node::rejoin) and still serves a stand-in that comes
// after: every step from 0 delivered, the run ended cleanly.
TEST(SimDds, ASimulatorAloneRejoinsTheDomainAndStillServesALateFlightStack) {
  const FlightRecord r = fly("straight.yaml", 0.5, 3, testDomain(0), 0.0, "rejoin", {"--rejoin-after", "1"},
                             [](const std::string& log) {
                               const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
                               while (std::chrono::steady_clock::now() < end) {
                                 std::ifstream in(log);
                                 const std::string text{std::istreambuf_iterator<char>(in), {}};
                                 if (text.find("joined the DDS domain again (2 so far)") != std::string::npos) return;
                                 std::this_thread::sleep_for(std::chrono::milliseconds(100));
                               }
                               ADD_FAILURE() << "the simulator never joined the domain again twice: see " << log;
                             });
  EXPECT_TRUE(r.ended_cleanly);
  EXPECT_EQ(r.sim_exit, 0);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps.front(), 0u);
  EXPECT_EQ(r.steps.size(), 100u) << "0.5 s at 200 Hz";
}
