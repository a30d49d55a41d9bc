#pragma once
// Statistics over the runs of one configuration (runs that differ only in
// their seed): mean, sample standard deviation, min and max of every figure of
// the metrics table (comparison.csv), the way the paper reports a planner's
// figures over several missions. Used by mcq_campaign's comparison page and
// campaign.json (docs/campaigns.md).
#include <cstddef>
#include <string>
#include <vector>

#include "report/csv_reader.hpp"

namespace mcq::ground {

struct FigureStats {
  std::string name;       // the metrics table's column
  std::size_t n = 0;      // runs with a finite value
  double mean = 0.0, stddev = 0.0, min = 0.0, max = 0.0;  // nan when n == 0; stddev 0 when n == 1
};

struct ConfigurationStats {
  std::string configuration;
  std::vector<std::string> runs;     // labels, in the table's order
  std::vector<FigureStats> figures;  // every numeric column of the table, in its order
};

// rows[i] of `metrics` belongs to configuration_of_row[i] (same length, else
// std::invalid_argument). Configurations in order of first appearance. A
// column is a figure if it is neither "label" nor "source"; a field that is
// not a finite number ("n/a", "", "nan") does not count.
std::vector<ConfigurationStats> configurationStats(const CsvTable& metrics,
                                                   const std::vector<std::string>& configuration_of_row);

// configuration,runs,<figure>_mean,<figure>_std,<figure>_n,<figure>_min,<figure>_max,...
std::string configurationsCsv(const std::vector<ConfigurationStats>& stats);

// A table of the headline figures as "mean ± std" with n.
std::string configurationsMarkdown(const std::vector<ConfigurationStats>& stats);

// Whether any configuration groups more than one run (else the table adds nothing).
bool groupsRuns(const std::vector<ConfigurationStats>& stats);

}  // namespace mcq::ground
