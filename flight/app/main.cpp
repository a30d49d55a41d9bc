// mcq_flight: the onboard flight stack process.
//   mcq_flight [--config TUNING.yaml] [--log-dir DIR] [--domain N] [--clock sim|system]
//              [--map-resolution M] [--max-range M] [--map-snapshot-every-s S]
//              [--checkpoint-every-s S] [--recover DIR]
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "app/flight_node.hpp"
#include "app/flight_tuning.hpp"
#include "dds/node.hpp"
#include "tool/cli.hpp"
#include "tool/exit_codes.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mcq_flight: MCQ onboard flight stack (mapping, frontiers, D*+, APF, NMPC) over Fast DDS"};
  std::string log_dir, log_file;
  int domain = -1;
  double resolution = 0.2, max_range = 30.0, latency = 0.1, nmpc_cap_s = 0.02, snapshot_every_s = 0.0;
  app.add_option("--log-dir", log_dir, "mission log folder (flight_log.csv, events.csv, map.bt, summary.txt)");
  app.add_option("--log-file", log_file, "also write the process log to this file");
  std::string keys_dir;
  bool no_security = false;
  app.add_option("--keys", keys_dir, "DDS-Security key folder (default $MCQ_KEYS; make one with ./mcq keys DIR; docs/security.md)");
  app.add_flag("--no-security", no_security, "DDS-Security off, e.g. to measure its cost (default: on unless $MCQ_SECURITY=off)");
  app.add_option("--domain", domain, "DDS domain id (default $MCQ_DOMAIN or 0)")->check(CLI::Range(0, 232));
  std::string config_file;
  app.add_option("--config", config_file, "tuning file (YAML; every key and its default: flight/config/tuning.yaml)");
  auto* resolution_opt =
      app.add_option("--map-resolution", resolution, "OctoMap resolution, m (overrides the tuning file)")
          ->check(CLI::Range(0.05, 2.0));
  auto* max_range_opt =
      app.add_option("--max-range", max_range, "sensor range R used for mapping, m (overrides the tuning file)")
          ->check(CLI::Range(1.0, 200.0));
  app.add_option("--map-snapshot-every-s", snapshot_every_s,
                 "write the map every S s of mission time to LOG_DIR/map_snapshots/map_SSSSS.bt (0 = off)")
      ->check(CLI::Number)
      ->check(CLI::Range(0.0, 1e6));
  double checkpoint_every_s = 5.0;
  app.add_option("--checkpoint-every-s", checkpoint_every_s,
                 "write LOG_DIR/checkpoint/ every S s of mission time, at each phase change and accepted plan "
                 "(0 = never; docs/restart.md)")
      ->check(CLI::Number)
      ->check(CLI::Range(0.0, 1e6));
  std::string recover_dir;
  app.add_option("--recover", recover_dir,
                 "a restarted flight: go on with the mission from DIR/checkpoint (DIR is the earlier process's "
                 "--log-dir, the default --log-dir here), appending to its logs (docs/restart.md)");
  app.add_option("--latency", latency, "exploration result latency after a scan, s")->check(CLI::Range(0.01, 2.0));
  std::string clock_name = "sim";
  app.add_option("--clock", clock_name,
                 "time source: sim (the simulator's clock topic, lockstep or real time) or system "
                 "(the flight computer's monotonic clock, which the vehicle's estimator stamps with)")
      ->check(CLI::IsMember({"sim", "system"}));
  app.add_option("--nmpc-time-cap", nmpc_cap_s, "real time: cap on one NMPC solve, s (0 = none)")
      ->check(CLI::Range(0.0, 0.05));
  std::vector<std::string> outages;
  app.add_option("--ground-link-outage", outages,
                 "test bench: cut the ground link for FOR s of simulated time from AT s (AT:FOR; repeatable; "
                 "docs/ground-link.md)");
  double link_wait_s = -1.0;
  app.add_option("--ground-link-wait-s", link_wait_s,
                 "lockstep: wall seconds a step where the ground link would be declared lost waits for a late "
                 "heartbeat (default 2; a delayed link needs more than its round trip, docs/ground-link.md)")
      ->check(CLI::Range(0.0, 600.0));
  bool print_tuning = false;
  app.add_flag("--print-tuning", print_tuning,
               "print the effective tuning (defaults, --config, map options) as YAML and exit");
  mcq::tool::addVersionFlag(app, "mcq_flight");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;

  // Exit codes (tool/exit_codes.hpp): what fails before the stack runs is
  // the input (tuning file, options: 2); what fails after is 3.
  bool running = false;
  try {
    auto logger = spdlog::stderr_color_mt("flight");
    // A restart appends to the process log, never truncates it.
    if (!log_file.empty())
      logger->sinks().push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file, recover_dir.empty()));
    logger->flush_on(spdlog::level::info);
    spdlog::set_default_logger(logger);

    mcq::dds::security::setProcessSettings(mcq::dds::security::settingsFromOptions(keys_dir, no_security));
    mcq::flight::FlightNodeConfig cfg;
    cfg.domain_id = domain >= 0 ? domain : mcq::dds::domainIdFromEnv(0);
    if (!recover_dir.empty()) {
      namespace fs = std::filesystem;
      if (log_dir.empty()) log_dir = recover_dir;
      std::error_code ec1, ec2;
      if (fs::weakly_canonical(log_dir, ec1) != fs::weakly_canonical(recover_dir, ec2))
        throw std::invalid_argument("--recover " + recover_dir + " and --log-dir " + log_dir +
                                    " name different folders: a restarted flight goes on with the logs of its checkpoint");
      // A missing or damaged checkpoint is named here, before anything flies.
      cfg.recover = mcq::onboard::CheckpointStore(log_dir).read();
      cfg.onboard.recorder.resume = true;
    }
    cfg.onboard.recorder.log_dir = log_dir;
    cfg.onboard.recorder.map_snapshot_every_s = snapshot_every_s;
    cfg.onboard.recorder.checkpoint_every_s = checkpoint_every_s;
    mcq::onboard::validate(cfg.onboard.recorder);  // a fractional second below 1 s is refused here
    cfg.onboard.exploration.latency_s = latency;

    // The tuning: compiled defaults, then the file, then the command line's
    // map options (flight_tuning.hpp; flight/config/tuning.yaml lists every key).
    mcq::flight::FlightTuning tuning = mcq::flight::defaultFlightTuning();
    if (!config_file.empty()) mcq::flight::applyFlightTuningFile(config_file, tuning);
    if (resolution_opt->count() > 0) tuning.pipeline.mapper.resolution_m = resolution;
    if (max_range_opt->count() > 0) tuning.pipeline.mapper.max_range_m = max_range;
    // Re-checked as a whole (CLI11 checked the options' ranges): a
    // command-line resolution must still divide the planner's.
    mcq::flight::validateFlightTuning(tuning, "command line");
    if (print_tuning) {
      std::fputs(mcq::flight::flightTuningYaml(tuning).c_str(), stdout);
      return 0;
    }
    cfg.onboard.ground_link = tuning.ground_link;
    if (link_wait_s >= 0.0) cfg.link_wait_wall_s = link_wait_s;
    for (const auto& o : outages) {
      const auto colon = o.find(':');
      double at = -1.0, len = -1.0;
      try {
        if (colon == std::string::npos) throw std::invalid_argument("no colon");
        std::size_t n1 = 0, n2 = 0;
        at = std::stod(o.substr(0, colon), &n1);
        len = std::stod(o.substr(colon + 1), &n2);
        if (n1 != colon || n2 != o.size() - colon - 1) throw std::invalid_argument("trailing text");
      } catch (const std::exception&) {
        throw std::invalid_argument("--ground-link-outage: expected AT:FOR in seconds, got '" + o + "'");
      }
      if (!std::isfinite(at) || at < 0.0 || !std::isfinite(len) || len <= 0.0)
        throw std::invalid_argument("--ground-link-outage " + o + ": AT must be >= 0 and FOR > 0 s");
      cfg.link_outages.push_back({at, len});
    }
    mcq::autonomy::FlightStackConfig& stack = tuning.stack;
    mcq::autonomy::ExplorationPipelineConfig& pipeline = tuning.pipeline;
    std::shared_ptr<mcq::flight::Clock> clock = mcq::flight::makeClock(*mcq::flight::clockSourceFromName(clock_name));
    // The NMPC's time cap (best iterate returned, event counted) reads wall
    // time when the clock is paced only: in lockstep a wall-clock cap would
    // make the run depend on the machine's load, so the cap clock reads 0.
    stack.controller.nmpc.max_solve_time_s = nmpc_cap_s;
    stack.controller.nmpc.now_s = [clock] { return clock->capClock_s(); };
    // What was flown, beside the mission log (a restart keeps the first
    // process's file: it flies the same tuning).
    if (!log_dir.empty() && !cfg.recover) {
      std::filesystem::create_directories(log_dir);
      std::ofstream(std::filesystem::path(log_dir) / "tuning.yaml")
          << "# mcq_flight's effective tuning (defaults, " << (config_file.empty() ? "no file" : config_file)
          << ", command line)\n"
          << mcq::flight::flightTuningYaml(tuning);
    }

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    running = true;
    mcq::flight::FlightNode node(cfg, clock, stack, pipeline);
    return node.run(g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcq_flight: error: %s\n", e.what());
    return running ? mcq::tool::kExitRuntimeFailure : mcq::tool::kExitBadInput;
  }
}
