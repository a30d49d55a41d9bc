#include "onboard/flight_recorder.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <algorithm>

namespace mcq::onboard {

void validate(const FlightRecorderConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(c.log_period_s)) throw std::invalid_argument("recorder.log_period_s: must be > 0");
  if (!positive(c.map_save_period_s)) throw std::invalid_argument("recorder.map_save_period_s: must be > 0");
  // Below a second two snapshots would share a file name (whole seconds).
  if (!std::isfinite(c.map_snapshot_every_s) || (c.map_snapshot_every_s != 0.0 && c.map_snapshot_every_s < 1.0))
    throw std::invalid_argument("recorder.map_snapshot_every_s: must be 0 (off) or at least 1 s");
  if (!std::isfinite(c.checkpoint_every_s) || c.checkpoint_every_s < 0.0)
    throw std::invalid_argument("recorder.checkpoint_every_s: must be 0 (off) or > 0 s");
}

std::string mapSnapshotPath(const std::string& log_dir, long second) {
  char name[32];
  std::snprintf(name, sizeof name, "map_%05ld.bt", second);
  return log_dir + "/map_snapshots/" + name;
}

FlightRecorder::FlightRecorder(const FlightRecorderConfig& config) : config_(config) {
  validate(config_);
  if (config_.log_dir.empty()) return;
  log_ = std::make_unique<autonomy::MissionLog>(config_.log_dir, config_.resume);
  if (config_.map_snapshot_every_s > 0.0) std::filesystem::create_directories(config_.log_dir + "/map_snapshots");
}

void FlightRecorder::event(double t_s, const std::string& code, const std::string& text) {
  if (log_) log_->event(t_s, code, text);
}

bool FlightRecorder::rowDue(double t_s, mission::Phase phase, bool mission_over) {
  // The record ends with the mission: rows after it would depend on when
  // the processes are stopped, not on the flight (same-seed runs compare it).
  if (!log_ || mission_over || t_s < next_row_t_s_ || phase == mission::Phase::Idle) return false;
  next_row_t_s_ = t_s + config_.log_period_s;
  return true;
}

bool FlightRecorder::mapDue(double t_s, mission::Phase phase) {
  if (!log_ || t_s < next_map_t_s_ || phase == mission::Phase::Idle) return false;
  next_map_t_s_ = t_s + config_.map_save_period_s;
  return true;
}

void FlightRecorder::missionStarted(double t_s) {
  snapshots_on_ = log_ && config_.map_snapshot_every_s > 0.0;
  start_t_s_ = t_s;
  next_snapshot_ = 1;
}

// Mission seconds are stamps less the start, both on the simulator's step
// grid: a tolerance of a microsecond keeps 59.999999999 from being before 60.
std::vector<std::string> FlightRecorder::snapshotsUpTo(double mission_s, bool inclusive) {
  std::vector<std::string> paths;
  if (!snapshots_on_) return paths;
  constexpr double kTol = 1e-6;
  for (;;) {
    const double due_s = static_cast<double>(next_snapshot_) * config_.map_snapshot_every_s;
    const bool reached = inclusive ? mission_s + kTol >= due_s : mission_s > due_s + kTol;
    if (!reached) break;
    paths.push_back(mapSnapshotPath(config_.log_dir, static_cast<long>(std::floor(due_s + kTol))));
    ++next_snapshot_;
  }
  return paths;
}

std::vector<std::string> FlightRecorder::snapshotsBefore(double scan_t_s) {
  return snapshotsUpTo(scan_t_s - start_t_s_, false);
}

std::vector<std::string> FlightRecorder::snapshotsAtEnd(double t_s) {
  auto paths = snapshotsUpTo(t_s - start_t_s_, true);
  snapshots_on_ = false;
  return paths;
}

void FlightRecorder::machine(const std::string& text) const {
  if (!on()) return;
  try {
    writeFileAtomically(config_.log_dir + "/machine.txt",
                        "# of the machine, not of the mission: the exploration steps' wall and CPU times, ms\n" + text);
  } catch (const CheckpointError&) {
    // Of the machine only: the mission's record does not depend on it.
  }
}

RecorderSchedule FlightRecorder::schedule() const {
  return {next_map_t_s_, snapshots_on_, start_t_s_, next_snapshot_};
}

void FlightRecorder::resume(const RecorderSchedule& s, double now_s) {
  next_row_t_s_ = 0.0;
  next_map_t_s_ = s.next_map_t_s;
  snapshots_on_ = log_ && s.snapshots_on && config_.map_snapshot_every_s > 0.0;
  start_t_s_ = s.start_t_s;
  next_snapshot_ = std::max(1L, s.next_snapshot);
  // The earlier process wrote these after its checkpoint; the ones due
  // since and not written come from the restored map at the next scan.
  constexpr double kTol = 1e-6;
  while (snapshots_on_) {
    const double due_s = static_cast<double>(next_snapshot_) * config_.map_snapshot_every_s;
    if (due_s > now_s - start_t_s_ + kTol) break;
    if (!std::filesystem::exists(mapSnapshotPath(config_.log_dir, static_cast<long>(std::floor(due_s + kTol))))) break;
    ++next_snapshot_;
  }
}

void FlightRecorder::sync() const {
  if (!on()) return;
  for (const char* f : {"flight_log.csv", "events.csv", "status_log.csv", "event_log.csv"})
    syncPath(config_.log_dir + "/" + f);
}

}  // namespace mcq::onboard
