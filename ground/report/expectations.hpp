#pragma once
// The verdict of a scenario run: each expectation of the scenario
// (plan/scenario_yaml.hpp, `expect:`) checked against what the run directory
// recorded (telemetry.csv, events.csv). Read-only on the run; no DDS.
#include <string>
#include <vector>

#include "plan/scenario_yaml.hpp"

namespace mcq::ground {

struct ExpectationCheck {
  std::string name;    // the expectation's key, e.g. "min_explored_m3"
  bool pass = false;
  std::string detail;  // what was measured against what, e.g. "explored 1234.5 m^3 >= 1000"
};

// One check per set expectation, in a fixed order. A missing or unreadable
// telemetry.csv / events.csv makes every check that needs it fail, saying so.
std::vector<ExpectationCheck> checkExpectations(const ScenarioExpectations& expect, const std::string& run_dir);

bool allPass(const std::vector<ExpectationCheck>& checks);
// verdict.txt: "PASS"/"FAIL" then one "PASS|FAIL name: detail" line per check.
std::string verdictText(const std::vector<ExpectationCheck>& checks);

}  // namespace mcq::ground
