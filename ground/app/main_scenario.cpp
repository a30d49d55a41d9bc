// mcq_scenario: the mission runner.
//   mcq_scenario SCENARIO.yaml [--world FILE] [--flight-config FILE] [--seed N] [--strategy NAME] [--time-budget S] [--out DIR] [--wall-limit S] [--containers]
// Starts mcq_sim, mcq_flight and `mcq_ground record` on a fresh DDS domain,
// uploads the plan, starts the mission, waits for its end, fetches the map,
// stops everything and builds the report; the last line printed is the
// report's path. Exit codes (tool/exit_codes.hpp): 0 landed (every check
// held), 1 not landed or a check failed, 2 bad input, 3 a runtime failure.
#include <atomic>
#include <csignal>
#include <cstdio>


#include "app/process.hpp"
#include "app/scenario_runner.hpp"
#include "plan/plan_error.hpp"
#include "tool/cli.hpp"
#include "tool/exit_codes.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  using namespace mcq::ground;
  CLI::App app{"mcq_scenario: fly a scenario (simulator + flight stack + ground recorder) and report"};
  app::ScenarioOptions o;
  std::uint64_t seed = 0;
  double wall = 0.0;
  app.add_option("scenario", o.scenario_path, "scenario YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--world", o.world_override, "world file instead of the scenario's")->check(CLI::ExistingFile);
  app.add_option("--flight-config", o.flight_config_override,
                 "flight tuning file instead of the scenario's flight_config (flight/config/tuning.yaml)")
      ->check(CLI::ExistingFile);
  auto* seed_opt = app.add_option("--seed", seed, "seed instead of the scenario's");
  app.add_option("--strategy", o.strategy,
                 "exploration.strategy instead of the plan's: incremental_frontier, nearest_frontier, graph_based");
  double budget = 0.0;
  auto* budget_opt = app.add_option("--time-budget", budget, "the plan's time_budget_s instead, s")
                         ->check(CLI::PositiveNumber);
  app.add_option("--out", o.out_dir, "run directory (default runs/<name>-<UTC time>)");
  auto* wall_opt = app.add_option("--wall-limit", wall, "wall-time limit, s")->check(CLI::PositiveNumber);
  app.add_option("--bin-dir", o.bin_dir, "folder of mcq_sim, mcq_flight, mcq_ground (default: this one's)");
  app.add_option("--upload-timeout", o.upload_timeout_s, "s to wait for the plan ack")
      ->check(CLI::PositiveNumber);
  app.add_option("--command-timeout", o.command_timeout_s, "s to wait for the start ack")
      ->check(CLI::PositiveNumber);
  app.add_option("--map-timeout", o.map_timeout_s, "s to wait for the map")->check(CLI::PositiveNumber);
  app.add_flag("--containers", o.containers,
               "run mcq_sim and mcq_flight as podman containers (build them first: ./mcq container build)");
  app.add_option("--sim-image", o.sim_image, "simulator image for --containers");
  app.add_flag("--allow-stale-images", o.allow_stale_images,
               "with --containers: fly images even if their binaries are not this build's");
  app.add_option("--flight-image", o.flight_image, "flight-stack image for --containers");
  app.add_option("--view", o.view_port,
                 "also serve a live view for Foxglove on ws://127.0.0.1:PORT (mcq_ground view, docs/foxglove.md)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--max-flight-restarts", o.max_flight_restarts,
                 "restart a flight process that dies unexpectedly with --recover at most N times (0: a dead "
                 "flight ends the run; docs/restart.md)")
      ->check(CLI::Range(0, 10));
  app.add_flag("--quiet", o.quiet, "no progress line (mission time, phase, volume, battery, speed-up)");
  app.add_flag("--mcap", o.mcap,
               "the recorder also writes mission.mcap, every topic's samples (docs/mcap.md; about 270 MB a "
               "simulated minute with the scans)");
  app.add_option("--progress-every", o.progress_every_s, "wall s between progress updates (default 0.5 on a terminal, 10 otherwise)")
      ->check(CLI::PositiveNumber);
  app.add_option("--keys", o.keys_dir,
                 "DDS-Security key folder for every process (default $MCQ_KEYS, else a fresh one in RUN_DIR/keys)");
  app.add_flag("--no-security", o.no_security, "DDS-Security off (measuring its cost; default $MCQ_SECURITY)");
  int domain = -1;
  auto* domain_opt = app.add_option("--domain", domain, "DDS domain for the whole run (default: a free one of 1..232, locked for the run)")
                         ->check(CLI::Range(0, 232));
  mcq::tool::addVersionFlag(app, "mcq_scenario");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;
  o.command_line = mcq::tool::commandLineOf(argc, argv);
  if (*domain_opt) o.domain = domain;
  if (*seed_opt) o.seed = seed;
  if (*wall_opt) o.wall_limit_s = wall;
  if (*budget_opt) o.time_budget_s = budget;

  // Ctrl-C / SIGTERM end the wait; the runner still stops its children,
  // fetches what it can and writes the summary.
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    return app::runScenario(o, stdout, stderr, g_stop);
  } catch (const PlanError& e) {
    std::fprintf(stderr, "mcq_scenario: %s is invalid:\n%s", e.source().c_str(), issueLines(e).c_str());
    return mcq::tool::kExitBadInput;
  } catch (const mcq::tool::BadInputError& e) {
    std::fprintf(stderr, "mcq_scenario: %s\n", e.what());
    return mcq::tool::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcq_scenario: error: %s\n", e.what());
    return mcq::tool::kExitRuntimeFailure;
  }
}
