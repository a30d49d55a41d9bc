#pragma once
// A scenario: which world, which plan, which seed, and the run limits. Read
// by mcq_scenario (ground/app) to start the simulator, flight and ground.
#include <cstdint>
#include <string>

#include "mission/plan.hpp"
#include "plan/plan_error.hpp"

namespace mcq::ground {

struct Scenario {
  std::string name;
  std::string world;               // resolved path of the world file
  std::string plan;                // resolved path of the plan file
  std::uint64_t seed = 1;          // for every std::mt19937_64 of the run
  bool lockstep = true;            // simulator steps only when the flight stack is done
  double wall_time_limit_s = 3600.0;  // the run is stopped after this much real time
  double sim_time_limit_s = 1200.0;   // ... or this much simulated time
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
