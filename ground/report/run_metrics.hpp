#pragma once
// Exploration metrics of one recorded run, the figures the paper compares
// planners on (Sec. 7 "Lava Tube Simulated Exploration Mission": explored volume over a 10 and a 15 minute
// mission, distance from base, forward-velocity and acceleration samples while
// exploring, near-hover share). Works on our own records and on a run of
// another planner exported to the same column names (docs/comparison.md).
#include <optional>
#include <string>
#include <vector>

#include "report/csv_reader.hpp"

namespace mcq::ground {

// One run, loaded: the samples the metrics and the comparison figures use.
struct RunSeries {
  std::string label;
  std::string source;        // the CSV file the samples came from
  std::vector<double> t_s;   // from the run's start (first sample = 0)
  std::vector<bool> exploring;  // phase explore/reposition (all true without a phase column)
  std::vector<double> x_m, y_m, z_m;
  std::vector<double> forward_m_s;         // along the heading (see derivedForward)
  std::vector<double> accel_m_s2;          // |dv/dt| (3-D magnitude), nan where unknown
  // The paper's acceleration samples ("change in forward velocity over dT"):
  // the signed change of forward velocity from the previous sample divided by
  // the time between them, m/s^2; nan for the first sample and where unknown.
  std::vector<double> fwd_accel_m_s2;
  // Yaw rate, rad/s: the column, else differences of the unwrapped yaw_rad
  // (used for the yaw metrics only); empty when the run records neither.
  std::vector<double> yaw_rate_rad_s;
  std::vector<double> explored_m3;         // empty when the run does not record it
  std::vector<double> distance_m;          // from base: the column, else from the first sample
  std::vector<double> energy_J;            // empty when not recorded
  std::vector<double> repositions;         // empty when not recorded
  std::vector<std::string> notes;          // how a missing column was derived
};

// A run directory (flight/flight_log.csv, the onboard record, if present, else
// telemetry.csv) or a CSV file. Required columns: t_s, x_m, y_m, z_m; every
// other column is optional (docs/comparison.md). Throws std::runtime_error
// naming the file and what is wrong.
RunSeries loadRun(const std::string& path, const std::string& label);
// The record loadRun reads from a run directory ("" if it holds none).
std::string runRecordFile(const std::string& run_dir);
RunSeries seriesFromTable(const CsvTable& table, const std::string& label, const std::string& source);

struct SampleStats {
  std::size_t n = 0;
  double mean = 0.0, stddev = 0.0, median = 0.0, p05 = 0.0, p95 = 0.0, max = 0.0;
};
// Statistics of the finite values (n = 0 if there are none).
SampleStats sampleStats(std::vector<double> values);

struct RunMetrics {
  std::string label, source;
  std::size_t samples = 0;
  double duration_s = 0.0;
  double exploring_s = 0.0;  // time in explore/reposition
  std::optional<double> explored_final_m3;
  std::optional<double> explored_at_600s_m3;  // the paper's 10 minute mark (nullopt: run shorter)
  std::optional<double> explored_at_900s_m3;  // the 15 minute mark
  std::optional<double> explored_per_exploring_s;  // m^3 per second of exploring
  double max_distance_m = 0.0;
  double path_length_m = 0.0;
  SampleStats forward;              // while exploring
  double near_hover_frac = 0.0;     // share of exploring samples with |v_fwd| < 0.1 m/s
  SampleStats accel;                // while exploring
  double low_accel_frac = 0.0;      // share of exploring samples with |a| < 0.1 m/s^2
  SampleStats fwd_accel;            // signed dv_fwd/dT while exploring (the paper's histogram)
  double fwd_accel_near_zero_frac = 0.0;  // share of those with |dv_fwd/dT| < 0.1 m/s^2
  // Yaw: the angle turned over the mission (integral of |yaw rate|), and the
  // share of the energy used while yawing (|yaw rate| > 0.1 rad/s over the
  // interval). The records carry no per-rotor speeds or yaw torque, so the
  // energy the yaw itself costs cannot be split from the rest: this is the
  // share of energy spent during yaw manoeuvres. nullopt without the columns.
  std::optional<double> yaw_total_rad;
  std::optional<double> yaw_energy_frac;
  std::optional<double> yaw_time_frac;  // share of the mission's time spent yawing
  std::optional<double> energy_used_J;
  std::optional<double> energy_per_m3_J;
  std::optional<double> repositions;
};

// Value at time t by linear interpolation; nullopt if t is outside the samples.
std::optional<double> valueAt(const std::vector<double>& t, const std::vector<double>& v, double t_query);

RunMetrics computeRunMetrics(const RunSeries& run);

}  // namespace mcq::ground
