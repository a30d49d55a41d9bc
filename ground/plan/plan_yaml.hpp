#pragma once
// The mission plan file (YAML). Format in docs/ground.md; examples in
// ground/plans/. Keys mirror mission::MissionPlan; unknown keys are errors.
#include <string>

#include "mission/plan.hpp"
#include "plan/plan_error.hpp"

namespace mcq::ground {

// Parses and validates (mission::validatePlan). Throws PlanError listing
// every issue with its field and 1-based line. Never crashes on junk.
mission::MissionPlan parsePlanYaml(const std::string& text, const std::string& source = "<text>");

// Reads the file (refused above kMaxYamlBytes) and parses it.
mission::MissionPlan loadPlanYaml(const std::string& path);

// The plan as YAML text in the same format (round-trips through parsePlanYaml).
std::string planToYaml(const mission::MissionPlan& plan);

}  // namespace mcq::ground
