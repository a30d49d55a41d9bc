// mcq_sim: the high-fidelity MCQ simulator process.
//   mcq_sim --world FILE [--lockstep|--realtime] [--seed N] [--duration S] ...
//   mcq_sim --world FILE --export-truth OUT.bt --resolution R
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "app/sim_node.hpp"
#include "dds/node.hpp"
#include "faults/fault_yaml.hpp"
#include "tool/cli.hpp"
#include "tool/exit_codes.hpp"
#include "world/truth_export.hpp"
#include "world/world.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

std::shared_ptr<const mcq::world::World> loadWorld(const std::string& path,
                                                   const std::vector<double>& start, double yaw) {
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml")
    return std::make_shared<const mcq::world::World>(mcq::world::World::fromYaml(path));
  if (start.size() != 3)
    throw std::runtime_error("--start X,Y,Z is required with a mesh world (" + path + ")");
  return std::make_shared<const mcq::world::World>(
      mcq::world::World::fromMesh(path, Eigen::Vector3d(start[0], start[1], start[2]), yaw));
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mcq_sim: Mars coaxial quadrotor simulator (6-DOF, CVODE, Embree lidar) over Fast DDS"};
  std::string world_path, vehicle_path, record_dir, log_file, truth_out, faults_path;
  std::vector<double> start;
  double start_yaw = 0.0, resolution = 0.2, duration = 0.0, rate_hz = 200.0, rt_factor = 1.0;
  double stall_timeout = 60.0, first_timeout = 0.0, rejoin_after = 10.0;
  double range_noise = -1, pos_noise = -1, vel_noise = -1, att_noise = -1, rate_noise = -1;
  std::uint64_t seed = 1;
  bool realtime = false;
  int domain = -1;
  app.add_option("--world", world_path, "world file: YAML (lava-tube schema) or mesh (OBJ/STL/PLY)")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--start", start, "start position X,Y,Z in m (mesh worlds)")->delimiter(',')->expected(3);
  app.add_option("--yaw", start_yaw, "start yaw in rad (mesh worlds)");
  app.add_option("--vehicle", vehicle_path, "vehicle parameter YAML (default: the Mars baseline)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "seed of the sensor and estimator noise");
  app.add_flag("--realtime", realtime, "pace to the wall clock instead of lockstep");
  app.add_option("--rt-factor", rt_factor, "real-time mode: simulated seconds per wall second")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--rate", rate_hz, "physics and lockstep rate, Hz")->check(CLI::Range(50.0, 2000.0));
  app.add_option("--duration", duration, "stop after this simulated time, s (0 = until stopped)")
      ->check(CLI::NonNegativeNumber);
  std::string keys_dir;
  bool no_security = false;
  app.add_option("--keys", keys_dir, "DDS-Security key folder (default $MCQ_KEYS; make one with ./mcq keys DIR; docs/security.md)");
  app.add_flag("--no-security", no_security, "DDS-Security off, e.g. to measure its cost (default: on unless $MCQ_SECURITY=off)");
  app.add_option("--domain", domain, "DDS domain id (default $MCQ_DOMAIN or 0)")->check(CLI::Range(0, 232));
  app.add_option("--record", record_dir, "folder for the ground-truth record (sim_truth.csv)");
  app.add_option("--log-file", log_file, "also log to this file");
  app.add_option("--stall-timeout", stall_timeout, "lockstep: wall s without a command before giving up");
  double command_stale = 0.25;
  app.add_option("--command-stale", command_stale,
                 "real time: report a gap of this many s of simulated time without a rotor command (the rotors "
                 "hold the last one meanwhile; 0 = not reported)")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--rejoin-after", rejoin_after,
                 "lockstep: no flight stack matched for S s while a step waits: join the DDS domain again (default 10; 0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--peer-timeout", first_timeout, "lockstep: wall s to wait for the first command (0 = forever)");
  app.add_option("--faults", faults_path,
                 "YAML file with a 'faults:' list (a scenario file carries its own): lidar_dropout, "
                 "rotor_degradation, battery_cell_loss on simulated time")
      ->check(CLI::ExistingFile);
  app.add_option("--range-noise", range_noise, "lidar range noise std, m");
  app.add_option("--pos-noise", pos_noise, "state estimate position noise std, m");
  app.add_option("--vel-noise", vel_noise, "state estimate velocity noise std, m/s");
  app.add_option("--att-noise", att_noise, "state estimate attitude noise std, rad");
  app.add_option("--rate-noise", rate_noise, "state estimate angular-rate noise std, rad/s");
  auto* truth_opt = app.add_option("--export-truth", truth_out,
                                   "write the voxelised ground truth (.bt) and exit");
  app.add_option("--resolution", resolution, "truth export resolution, m")
      ->check(CLI::Range(0.02, 5.0))->needs(truth_opt);
  mcq::tool::addVersionFlag(app, "mcq_sim");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;

  // Exit codes (tool/exit_codes.hpp): what fails before the simulation runs
  // is the input (world, vehicle, faults: 2); what fails after is 3.
  bool running = false;
  try {
    mcq::dds::security::setProcessSettings(mcq::dds::security::settingsFromOptions(keys_dir, no_security));
    auto console = spdlog::stderr_color_mt("sim");
    if (!log_file.empty()) {
      auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file, true);
      console->sinks().push_back(file);
    }
    console->flush_on(spdlog::level::info);
    spdlog::set_default_logger(console);

    auto world = loadWorld(world_path, start, start_yaw);

    if (!truth_out.empty()) {
      const auto stats = mcq::world::exportTruth(*world, resolution, truth_out);
      std::printf("truth written to %s: resolution %.3f m, free %.1f m^3, occupied %.1f m^3\n",
                  truth_out.c_str(), resolution, stats.free_volume_m3, stats.occupied_volume_m3);
      return 0;
    }

    mcq::sim::SimulationConfig cfg;
    cfg.dt_s = 1.0 / rate_hz;
    // Stage times for <record dir>/machine.txt (wall: the lidar runs on two threads).
    cfg.stopwatch_s = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
    cfg.vehicle.vehicle = vehicle_path.empty() ? mcq::dynamics::VehicleParams::marsBaseline()
                                               : mcq::dynamics::VehicleParams::fromYaml(vehicle_path);
    cfg.lidar.seed = seed;
    cfg.estimator.seed = seed + 1;
    cfg.imu.seed = seed + 2;
    if (range_noise >= 0) cfg.lidar.range_noise_std_m = range_noise;
    if (pos_noise >= 0) cfg.estimator.pos_std_m = pos_noise;
    if (vel_noise >= 0) cfg.estimator.vel_std_m_s = vel_noise;
    if (att_noise >= 0) cfg.estimator.att_std_rad = att_noise;
    if (rate_noise >= 0) cfg.estimator.rate_std_rad_s = rate_noise;
    if (!faults_path.empty()) {
      cfg.faults = mcq::sim::loadFaultsYaml(faults_path);
      for (const auto& f : cfg.faults.faults()) spdlog::info("fault scheduled: {}", mcq::sim::describe(f));
    }

    mcq::sim::SimNodeConfig node_cfg;
    node_cfg.domain_id = domain >= 0 ? domain : mcq::dds::domainIdFromEnv(0);
    node_cfg.lockstep = !realtime;
    node_cfg.duration_s = duration;
    node_cfg.realtime_factor = rt_factor;
    node_cfg.stall_timeout_s = stall_timeout;
    node_cfg.first_command_timeout_s = first_timeout;
    node_cfg.rejoin_after_s = rejoin_after;
    node_cfg.command_stale_s = command_stale;
    node_cfg.record_dir = record_dir;
    if (!record_dir.empty()) std::filesystem::create_directories(record_dir);

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    running = true;
    mcq::sim::SimNode node(node_cfg, std::make_unique<mcq::sim::Simulation>(cfg, world));
    return node.run(g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcq_sim: error: %s\n", e.what());
    return running ? mcq::tool::kExitRuntimeFailure : mcq::tool::kExitBadInput;
  }
}
