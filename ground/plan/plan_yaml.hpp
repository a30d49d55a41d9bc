#pragma once
// The mission plan file (YAML). Format in docs/ground-station.md; examples in
// ground/plans/. Keys mirror mission::MissionPlan; unknown keys are errors.
#include <string>

#include "mission/plan.hpp"
#include "plan/plan_error.hpp"

namespace mcq::ground {

// Parses and validates (mission::validatePlan). Throws PlanError listing
// every issue with its field and 1-based line. Never crashes on junk.
// A trajectory's CSV file path is taken relative to base_dir; empty: the
// folder of source when it is a file path, else the working directory.
mission::MissionPlan parsePlanYaml(const std::string& text, const std::string& source = "<text>",
                                   const std::string& base_dir = "");

// Reads the file (refused above kMaxYamlBytes) and parses it.
mission::MissionPlan loadPlanYaml(const std::string& path);

// The plan as YAML text in the same format (round-trips through parsePlanYaml;
// a trajectory is written as its expanded points).
std::string planToYaml(const mission::MissionPlan& plan);

}  // namespace mcq::ground
