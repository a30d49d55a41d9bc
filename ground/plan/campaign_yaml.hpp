#pragma once
// A campaign: several scenario runs flown one after the other and compared
// (mcq_campaign, ground/app), the way the paper flies 10 and 15 minute
// missions and sets them against another planner. Recorded runs of other
// planners (CSV exports, docs/comparison.md) join the comparison as baselines.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "plan/plan_error.hpp"

namespace mcq::ground {

struct CampaignRun {
  std::string label;                  // unique; names the run's folder and its legend entry
  std::string scenario;               // resolved path of the scenario file
  std::optional<std::uint64_t> seed;  // instead of the scenario's
  std::string world;                  // instead of the scenario's (resolved; empty: the scenario's)
  std::string flight_config;          // flight tuning file instead of the scenario's (resolved; empty: the scenario's)
  std::string strategy;               // exploration.strategy instead of the plan's (docs/baselines.md; empty: the plan's)
};

struct CampaignBaseline {
  std::string label;
  std::string run;  // resolved path: a run directory or a CSV file
};

struct Campaign {
  std::string name;
  std::string description;
  std::vector<CampaignRun> runs;            // at least one
  std::vector<CampaignBaseline> baselines;  // may be empty
};

// Throws ScenarioError (field + line for every issue). Relative paths are
// resolved as in scenario files: the campaign's folder, then the repo root.
Campaign parseCampaignYaml(const std::string& text, const std::string& campaign_dir,
                           const std::string& source = "<text>", const std::string& repo_root = "");
Campaign loadCampaignYaml(const std::string& path, const std::string& repo_root = "");

// Labels become folder names and CSV fields: letters, digits, '-', '_', '.'.
bool validRunLabel(const std::string& label);

}  // namespace mcq::ground
