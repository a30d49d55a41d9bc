#pragma once
// mcq_campaign: flies every run of a campaign file (ground/plan/campaign_yaml.hpp)
// with the scenario runner, `jobs` at a time (each on a DDS domain of its
// own), then compares them, with any baselines of other planners, into
// <out>/comparison (ground/report/comparison.hpp).
#include <atomic>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario_runner.hpp"

namespace mcq::ground::app {

struct CampaignOptions {
  std::string campaign_path;
  std::string out_dir;             // empty: runs/<campaign>-<UTC time>
  std::vector<std::string> only;   // labels to fly (empty: all); the others' earlier runs are reused if present
  ScenarioOptions scenario;        // bin dir, containers, wall limit, timeouts: applied to every run
  int jobs = 1;                    // --jobs: runs flown at once (> 1: each run's output in <out>/<label>.log)
  bool resume = false;             // --resume: a run whose folder has a summary.txt with an outcome is kept
  // --task I: fly run I only (0-based, the campaign's order, matrix
  // expanded) and compare nothing: one task of a Slurm job array.
  std::optional<std::size_t> task;
  bool compare_only = false;       // --compare-only: fly nothing, compare the runs already in --out
};

struct CampaignRunResult {
  std::string label, configuration, run_dir;
  int exit_code = -1;     // of the scenario runner; -1: not flown
  bool kept = false;      // --resume: an earlier run's folder was kept
  std::string outcome;    // summary.txt "outcome:" of the run dir
  std::string verdict;    // summary.txt "verdict:"
};

// "key: value" of a summary.txt ("" if absent or unreadable).
std::string summaryValue(const std::string& summary_txt, const std::string& key);

// Returns 0 if every run exited 0 and the comparison (tables and figures) was
// built; 1 on a bad campaign file or a failed comparison; else the first
// failing run's exit code. A failed run does not stop the campaign: the
// comparison takes every run that recorded telemetry. Writes <out>/campaign.txt
// and <out>/campaign.json (every run, and each configuration's statistics over
// its runs). With --task only that run is flown and nothing else written.
int runCampaign(const CampaignOptions& options, std::FILE* out, std::FILE* log, const std::atomic<bool>& stop);

}  // namespace mcq::ground::app
