#pragma once
// What the vehicle keeps of a mission, on simulated time: flight_log.csv
// rows every log_period_s while a mission is flown, events.csv, map.bt every
// map_save_period_s, summary.txt at the end (autonomy::MissionLog writes the
// files), machine.txt beside it (what depends on the machine: the
// exploration steps' wall and CPU times; every other file of a lockstep run
// is the same for a seed), and map snapshots for coverage-over-time studies:
//
//   <log dir>/map_snapshots/map_SSSSS.bt   SSSSS = mission seconds, 5 digits
//
// every map_snapshot_every_s of mission time from the start command. The
// snapshot of second S is the map of every scan mapped whose stamp is at
// most S: it is written on the exploration job, before the first scan after
// S goes into the map, so a lockstep run writes the same files whatever the
// thread scheduling. Snapshots stop at the end of the mission (the scans
// after it depend on when the processes are stopped); those due by then
// are written from the final map.

#include <memory>
#include <string>
#include <vector>

#include "autonomy/flight_stack.hpp"
#include "autonomy/mission_log.hpp"
#include "onboard/checkpoint.hpp"

namespace mcq::onboard {

struct FlightRecorderConfig {
  std::string log_dir;              // empty: nothing is written
  double log_period_s = 0.1;        // flight_log.csv at 10 Hz
  double map_save_period_s = 60.0;  // map.bt refreshed every this much simulated time
  double map_snapshot_every_s = 0.0;  // 0: no snapshots; else >= 1 s
  // A checkpoint (onboard/checkpoint.hpp) every this much mission time while
  // a mission is flown, and at each phase change and accepted plan; 0: none.
  double checkpoint_every_s = 5.0;
  // A restarted flight: the logs of the earlier process are appended to.
  bool resume = false;
};

// Throws std::invalid_argument naming the field.
void validate(const FlightRecorderConfig& config);

// The snapshot file of mission second `second` in `log_dir`.
std::string mapSnapshotPath(const std::string& log_dir, long second);

class FlightRecorder {
 public:
  explicit FlightRecorder(const FlightRecorderConfig& config);
  bool on() const { return log_ != nullptr; }
  const FlightRecorderConfig& config() const { return config_; }

  void event(double t_s, const std::string& code, const std::string& text);
  // After a control step at t_s: whether a flight_log.csv row is due (and
  // the next one scheduled), whether map.bt is.
  bool rowDue(double t_s, mission::Phase phase, bool mission_over);
  void row(const autonomy::FlightStatus& status) { log_->record(status); }
  bool mapDue(double t_s, mission::Phase phase);
  std::string mapPath() const { return config_.log_dir + "/map.bt"; }

  // Snapshots: counted from the start command at t_s.
  void missionStarted(double t_s);
  // The snapshots due before a scan stamped scan_t_s is mapped.
  std::vector<std::string> snapshotsBefore(double scan_t_s);
  // The mission is over at t_s: the snapshots due by then; no more after.
  std::vector<std::string> snapshotsAtEnd(double t_s);

  void summary(const autonomy::FlightStatus& status, const std::string& extra) { log_->summary(status, extra); }
  // machine.txt: "key: value" lines of the machine's times.
  void machine(const std::string& text) const;

  // For a checkpoint: the schedules, and a recorder going on with them after
  // a restart at now_s (a row at the next step; the snapshots whose files
  // the earlier process wrote are not written again).
  RecorderSchedule schedule() const;
  void resume(const RecorderSchedule& s, double now_s);
  // Every file of the record that is written row by row, flushed to the
  // disk (fsync): at phase changes and at the end.
  void sync() const;

 private:
  std::vector<std::string> snapshotsUpTo(double mission_s, bool inclusive);

  FlightRecorderConfig config_;
  std::unique_ptr<autonomy::MissionLog> log_;
  double next_row_t_s_ = 0.0, next_map_t_s_ = 0.0;
  bool snapshots_on_ = false;   // a mission is running and snapshots are asked for
  double start_t_s_ = 0.0;
  long next_snapshot_ = 1;      // index k of the next snapshot, at k x map_snapshot_every_s
};

}  // namespace mcq::onboard
