#pragma once
// A campaign: several scenario runs flown and compared (mcq_campaign,
// ground/app), the way the paper flies 10 and 15 minute missions and sets
// them against another planner. Runs are listed one by one (`runs:`) or as a
// run matrix (`matrix:` strategies x worlds x seeds x budgets), or both.
// Recorded runs of other planners (CSV exports, docs/comparison.md) join the
// comparison as baselines. docs/campaigns.md has the format.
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
  std::optional<double> time_budget_s;  // the plan's time_budget_s instead
  // Runs of one configuration differ only in their seed; the campaign's
  // statistics are over each configuration's runs. A listed run is its own
  // configuration unless it names one; a matrix run's is its label without
  // the seed.
  std::string configuration;
};

struct CampaignBaseline {
  std::string label;
  std::string run;  // resolved path: a run directory or a CSV file
};

struct Campaign {
  std::string name;
  std::string description;
  std::vector<CampaignRun> runs;            // at least one: the listed runs, then the matrix's
  std::vector<CampaignBaseline> baselines;  // may be empty
};

// Throws ScenarioError (field + line for every issue). Relative paths are
// resolved as in scenario files: the campaign's folder, then the repo root.
Campaign parseCampaignYaml(const std::string& text, const std::string& campaign_dir,
                           const std::string& source = "<text>", const std::string& repo_root = "");
Campaign loadCampaignYaml(const std::string& path, const std::string& repo_root = "");

// Labels become folder names and CSV fields: letters, digits, '-', '_', '.'.
bool validRunLabel(const std::string& label);

// A matrix run's label: <strategy>__<world>__s<seed>__<budget>s, each part
// present only where the matrix has that axis ("run" if it has none); its
// configuration is the same without the seed part.
std::string matrixRunLabel(const std::string& strategy, const std::string& world,
                           const std::optional<std::uint64_t>& seed, const std::optional<double>& budget_s);

// At most this many runs in one campaign (a matrix's product included).
inline constexpr std::size_t kMaxCampaignRuns = 1000;

}  // namespace mcq::ground
