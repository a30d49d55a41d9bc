#pragma once
// The live progress line of a mission run (mcq_scenario, mcq_campaign,
// ./mcq demo): mission time of budget, phase, explored volume, battery, wall
// time and speed-up, read from the run's telemetry.csv as the recorder
// writes it (the runner itself holds no DDS participant). No DDS.
#include <cstdio>
#include <optional>
#include <string>

namespace mcq::ground::app {

// What the line shows of the latest telemetry row.
struct ProgressSample {
  double t_s = 0.0;             // the row's stamp (mission clock)
  std::string phase;
  double mission_time_s = 0.0;
  double explored_volume_m3 = 0.0;
  double battery_soc = 0.0;     // 0..1
};

// The last complete row of a telemetry.csv (report/run_files.hpp columns),
// reading only the file's tail; nullopt while it has none (or is missing).
// A row being written (no newline yet) is not read.
std::optional<ProgressSample> lastTelemetryRow(const std::string& telemetry_csv);

// "mission 312/900 s  explore  37724 m3  battery 78 %  wall 41 s  7.6x real time"
// (budget <= 0: "mission 312 s"; speed_up <= 0: left out).
std::string renderProgress(const ProgressSample& s, double time_budget_s, double wall_s, double speed_up);

enum class ProgressMode {
  kQuiet,    // nothing
  kLines,    // one line per update (not a terminal): every `every_s` of wall time, when the row changed
  kInPlace,  // one line rewritten in place ('\r') on a terminal, ended at finish()
};

class ProgressReporter {
 public:
  ProgressReporter(std::FILE* out, ProgressMode mode, std::string telemetry_csv, double time_budget_s,
                   double every_s);
  // Called from the runner's wait loop with its wall clock; prints when due.
  void poll(double wall_s);
  // Ends an in-place line with a newline (nothing otherwise).
  void finish();
  int linesPrinted() const { return lines_; }

 private:
  std::FILE* out_;
  ProgressMode mode_;
  std::string csv_;
  double budget_s_, every_s_;
  double next_wall_s_ = 0.0;
  std::optional<ProgressSample> first_, last_;
  double first_wall_s_ = 0.0;
  bool open_line_ = false;
  int lines_ = 0;
};

// kInPlace on a terminal, kLines otherwise, kQuiet when quiet.
ProgressMode progressModeFor(std::FILE* out, bool quiet);

}  // namespace mcq::ground::app
