#pragma once
// A scenario: which world, which plan, which seed, and the run limits. Read
// by mcq_scenario (ground/app) to start the simulator, flight and ground.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mission/plan.hpp"
#include "plan/plan_error.hpp"

namespace mcq::ground {

// What a scenario run must show to pass (a hardware-in-the-loop style test
// case): each set field is one check on the run directory
// (ground/report/expectations.hpp). Nothing set: no verdict.
struct ScenarioExpectations {
  std::optional<std::string> outcome;                 // last phase: landed, aborted, ...
  std::optional<double> min_explored_m3;              // final explored volume
  std::optional<long long> max_collisions;            // simulator "collision" events
  std::optional<long long> min_repositions;
  std::optional<long long> max_repositions;            // e.g. no re-position flapping
  std::optional<double> max_mission_time_s;           // last mission_time_s
  std::optional<double> min_final_soc;                // last battery state of charge, 0..1
  std::optional<double> max_final_distance_from_base_m;
  std::vector<std::string> phases;                    // each must be seen in telemetry
  std::vector<std::string> events;                    // event codes that must appear
  std::vector<std::string> absent_events;             // event codes that must not appear
  std::vector<std::string> event_texts;               // each must occur in some event's text
  bool any() const {
    return outcome || min_explored_m3 || max_collisions || min_repositions || max_repositions || max_mission_time_s ||
           min_final_soc || max_final_distance_from_base_m || !phases.empty() || !events.empty() ||
           !absent_events.empty() || !event_texts.empty();
  }
};

// A cut of the ground<->flight link, on the mission's simulated time
// (`ground_link: {outages: [{at_s, for_s}]}`; mcq_flight --ground-link-outage).
struct LinkOutage {
  double at_s = 0.0;   // start, s of simulated time
  double for_s = 0.0;  // length, s
};

// Conditions of the ground<->vehicle link in wall-clock time
// (`ground_link: {delay_s, loss}`): mcq_scenario puts the ground processes
// into a network namespace of their own, behind a veth pair that delays and
// drops (docs/ground-link.md). Both 0: no namespace, the link of a plain run.
struct LinkConditions {
  double delay_s = 0.0;  // one way, each direction, s of wall time (0 .. kMaxDelay_s)
  double loss = 0.0;     // fraction of the packets dropped, each direction (0 .. kMaxLoss)
  static constexpr double kMaxDelay_s = 30.0;
  static constexpr double kMaxLoss = 0.5;
  bool any() const { return delay_s > 0.0 || loss > 0.0; }
};

// The test bench kills the flight process (SIGKILL) at mission time at_s and
// restarts it with --recover after down_s of wall time (`flight_restart:
// {at_s, down_s}`; docs/restart.md).
struct FlightRestart {
  double at_s = 0.0;    // mission time (the flight's status), s
  double down_s = 0.0;  // wall time the flight stays down, s
};

struct Scenario {
  std::string name;
  std::string world;               // resolved path of the world file
  std::string plan;                // resolved path of the plan file
  // The flight stack's tuning file (mcq_flight --config; flight/config/tuning.yaml
  // lists every key). Resolved path; empty: the compiled defaults.
  std::string flight_config;
  // The simulated vehicle's numbers (mcq_sim --vehicle; docs/vehicle.md and
  // simulator/dynamics/params/mcq_baseline.yaml list every key): battery
  // capacity, mass, rotors, air density, ... Resolved path, checked with the
  // simulator's own parser at load; empty: the Mars baseline.
  std::string vehicle;
  // > 0: the flight saves its map every this many mission seconds
  // (mcq_flight --map-snapshot-every-s), for coverage over time
  // (mcq_ground coverage). 0: only the final map.
  double map_snapshot_every_s = 0.0;
  std::uint64_t seed = 1;          // for every std::mt19937_64 of the run
  bool lockstep = true;            // simulator steps only when the flight stack is done
  double wall_time_limit_s = 3600.0;  // the run is stopped after this much real time
  double sim_time_limit_s = 1200.0;   // ... or this much simulated time
  // Test-bench faults (`faults:` list, schema in idl/dictionary/faults/fault_yaml.hpp):
  // validated here, applied by mcq_sim, which reads them from the scenario file.
  std::size_t fault_count = 0;
  std::string faults_file;            // the scenario file itself when it has faults
  std::vector<LinkOutage> ground_link_outages;  // docs/ground-link.md
  LinkConditions ground_link;                   // delay and loss (docs/ground-link.md)
  std::optional<FlightRestart> flight_restart;  // docs/restart.md
  ScenarioExpectations expect;
};

struct ScenarioLoadOptions {
  // Relative paths are tried against the scenario file's folder first, then
  // against repo_root. Empty: the nearest parent folder of the scenario file
  // that holds ground/ and simulator/, else the source tree this was built from.
  std::string repo_root;
  bool require_files = true;  // a world/plan file that exists nowhere is an error
};

// Throws ScenarioError (field + line for every issue).
Scenario parseScenarioYaml(const std::string& text, const std::string& scenario_dir,
                           const ScenarioLoadOptions& options = {},
                           const std::string& source = "<text>");
Scenario loadScenarioYaml(const std::string& path, const ScenarioLoadOptions& options = {});

// loadPlanYaml(scenario.plan).
mission::MissionPlan loadScenarioPlan(const Scenario& scenario);

}  // namespace mcq::ground
