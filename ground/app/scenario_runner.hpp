#pragma once
// mcq_scenario: flies one scenario end to end with real processes.
//   sim (mcq_sim) + flight (mcq_flight) + recorder (mcq_ground record), each
//   on a fresh DDS domain; then upload, start, wait for the end (or the wall
//   limit), fetch the map, stop flight and sim, build the report.
// The run directory layout is stable (docs/ground-station.md).
#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "plan/scenario_yaml.hpp"

namespace mcq::ground::app {

struct RunLayout {
  std::string root;
  std::string map_bt, map_pcd, map_xyz, telemetry_csv, events_csv, report_html, summary_txt, machine_txt, verdict_txt;
  std::string logs_dir, sim_log, sim_console_log, flight_log, ground_log;
  std::string sim_dir, flight_dir, inputs_dir;
  static RunLayout at(const std::string& root);
  // Creates root, logs/, sim/, flight/, inputs/. Throws std::runtime_error naming the folder.
  void create() const;
};

struct ScenarioOptions {
  std::string scenario_path;
  std::string world_override;              // --world
  std::string flight_config_override;      // --flight-config (tuning file instead of the scenario's)
  std::optional<std::uint64_t> seed;       // --seed
  std::string strategy;                    // --strategy: the plan's exploration.strategy instead (docs/baselines.md)
  std::optional<double> time_budget_s;     // --time-budget: the plan's time_budget_s instead
  std::string out_dir;                     // --out (empty: runs/<name>-<UTC time>)
  std::optional<double> wall_limit_s;      // --wall-limit
  std::string bin_dir;                     // folder of mcq_sim, mcq_flight, mcq_ground (empty: ours)
  std::optional<int> domain;               // --domain (default: the first free of 1..232, dds/domain_lock.hpp)
  bool containers = false;                 // --containers: sim and flight in podman (docs/containers.md)
  bool allow_stale_images = false;         // --allow-stale-images: fly images whose binary is not bin_dir's
  std::string sim_image = "localhost/mcq_sim:latest";
  std::string flight_image = "localhost/mcq_flight:latest";
  double upload_timeout_s = 60.0;          // the flight may take a while to come up
  double command_timeout_s = 15.0;
  double start_retry_s = 60.0;             // a rejected start is asked again for this long
  double map_timeout_s = 60.0;
  double stop_grace_s = 10.0;
  std::string command_line;                // the command that asked for the run, for summary.txt
  bool quiet = false;                      // --quiet: no progress line
  double progress_every_s = 0.0;           // wall s between progress updates (0: 0.5 on a terminal, 10 otherwise)
  bool mcap = false;                       // --mcap: the recorder also writes mission.mcap (docs/mcap.md)
  int view_port = -1;                      // --view PORT: also a live Foxglove view on 127.0.0.1:PORT (docs/foxglove.md); < 0: none
  // DDS-Security (docs/security.md): a key folder of one's own (--keys, else
  // $MCQ_KEYS); without one, a fresh set is made in the run folder (keys/).
  std::string keys_dir;
  bool no_security = false;                // --no-security (or $MCQ_SECURITY=off): measuring its cost
  // The flight's watchdog (docs/restart.md): a flight process that dies
  // while the mission runs is started again with --recover, at most this
  // many times (the scenario's own flight_restart is not counted).
  int max_flight_restarts = 3;
};

// The scenario with the command-line overrides applied. Throws
// std::runtime_error naming the option if an override is invalid.
Scenario applyOverrides(Scenario scenario, const ScenarioOptions& options);

// "runs/<name>-YYYYmmddTHHMMSSZ" (UTC) below base.
std::string defaultRunDir(const std::string& base, const std::string& name, std::int64_t unix_time_s);

// Folder of the running executable (/proc/self/exe).
std::string selfBinDir();

// The phase of the last row of a telemetry.csv, "" if none.
std::string lastPhase(const std::string& telemetry_csv);

struct RunSummary {
  std::string scenario_name, scenario_path, world, plan;
  std::string command_line;   // the exact command (ScenarioOptions::command_line)
  std::string flight_config;  // the tuning file as flown (the run's copy), "" = defaults
  std::uint64_t seed = 0;
  bool lockstep = true;
  int domain = 0;
  std::string security;        // "on (keys: DIR)" or "off"
  std::string outcome;         // "landed", "aborted", "wall time limit", ...
  bool clean = false;          // exit 0
  double wall_time_s = 0.0;
  struct Step {
    std::string name;          // "sim", "flight", "record", "upload", "start", "map", "report"
    std::string command;
    std::optional<int> exit_code;  // nullopt: not run
  };
  std::vector<Step> steps;
  std::string report_path;     // empty if the report failed
  std::size_t faults = 0;      // test-bench faults scheduled in the simulator
  std::string verdict;         // "PASS", "FAIL (k of n checks)", empty: no expectations
  std::string ground_link;     // machine.txt's lines on the ground's namespace, "" without link conditions
  RunLayout layout;
  // Each time the flight process went down and what the watchdog did.
  struct FlightRestart {
    std::string cause;           // "flight_restart fault (SIGKILL)" or "died unexpectedly"
    int exit_code = 0;           // of the process that went down
    bool restarted = false;      // started again with --recover
    std::string note;            // why not, or what it was restarted with
    double mission_time_s = -1;  // the last status's mission time before it went down (machine.txt)
    double down_wall_s = 0.0;    // wall time from its end to the restart (machine.txt)
  };
  std::vector<FlightRestart> flight_restarts;
};

// The phase and mission time of the last complete row of a flight's
// status_log.csv (nullopt: no row yet). Reads the end of the file only.
std::optional<std::pair<std::string, double>> lastFlightStatus(const std::string& status_log_csv);

// The text of summary.txt ("key: value" lines): what a lockstep run gives
// the same for a seed (and the same command).
std::string formatSummary(const RunSummary& s);
// The text of machine.txt: what depends on the machine (DDS domain, wall
// time, host).
std::string formatMachine(const RunSummary& s);

// Runs everything; progress to `log`; returns the process exit code
// (tool/exit_codes.hpp): 0 when the mission ended cleanly (landed) -- with
// expectations, when every check held -- and the report was built; 1 when
// it did not land or a check failed; 3 when only the report failed. The last line printed to `out` is the
// report's path (after the verdict line, if any). `stop` (SIGINT/SIGTERM) ends the wait early; the children
// are still stopped and the run dir still completed.
int runScenario(const ScenarioOptions& options, std::FILE* out, std::FILE* log,
                const std::atomic<bool>& stop);

}  // namespace mcq::ground::app
