#pragma once
// Side-by-side comparison of recorded runs (planners, settings, seeds), the
// way the paper compares its framework with GBPlanner: a metrics table
// (comparison.csv, comparison.md) and overlaid figures (comparison.html,
// drawn by make_comparison.py). docs/comparison.md has the formats.
#include <string>
#include <vector>

#include "report/report.hpp"
#include "report/run_metrics.hpp"

namespace mcq::ground {

struct RunSpec {
  std::string path;   // run directory or CSV file
  std::string label;  // empty: the directory or file name
  // Runs of one configuration differ only in their seed (empty: the label);
  // when a configuration has several runs, the comparison adds their mean and
  // spread (configurations.csv, report/configuration_stats.hpp).
  std::string configuration;
};

// "PATH" or "LABEL=PATH" (the command line's form). A label may not be empty
// or hold a comma (it is a CSV field and a legend entry).
RunSpec parseRunSpec(const std::string& text);

// The metrics table: one row per run, a header naming every figure with its unit.
std::string metricsCsv(const std::vector<RunMetrics>& runs);
std::string metricsMarkdown(const std::vector<RunMetrics>& runs, const std::vector<RunSeries>& series);

// One run's samples as the figures use them (t from the mission start, the
// derived columns filled in): series/runN.csv of the output directory.
std::string seriesCsv(const RunSeries& run);

struct ComparisonResult {
  std::vector<RunMetrics> metrics;
  std::string csv_path, markdown_path, html_path;  // html_path empty if the figures failed
  std::string configurations_csv_path;            // empty when no configuration has several runs
  std::string figures_error;                       // why there are no figures ("" if there are)
};

// Loads every run (a bad one throws std::runtime_error naming it: nothing is
// written then), writes comparison.csv and comparison.md into out_dir
// (created), then the figures and comparison.html. The tables do not need
// python; a missing matplotlib leaves the figures out with figures_error set.
ComparisonResult buildComparison(const std::vector<RunSpec>& runs, const std::string& out_dir,
                                 const ReportConfig& config = {});

// The drawing script buildComparison uses (MCQ_COMPARISON_SCRIPT overrides it).
std::string comparisonScriptPath();

}  // namespace mcq::ground
