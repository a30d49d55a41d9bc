#pragma once
// What a flight computer that restarts needs to go on with its mission,
// written to <log dir>/checkpoint/ while it flies and read back by
// `mcq_flight --recover` (docs/restart.md):
//
//   checkpoint.txt      the state: plan, phase, home, mission clock, the
//                       energy and battery estimate, the hold point, the
//                       counters of the record and of the command gate, the
//                       last status and event sequence numbers, and the
//                       name, size and checksum of the map file
//   map-NNNNNN.bt       the map as OctoMap's binary (.bt) file
//
// Both are written to a temporary file, flushed to the disk (fsync) and
// renamed into place, the map first: a reader sees the previous checkpoint
// or the new one, never half of one, and a checkpoint never names a map
// that is not complete. The text ends with a checksum of everything before
// it, so a file damaged on the disk is refused, named, rather than flown.
//
// Plain C++ and POSIX files: no DDS, no clock (times are mission-clock
// stamps handed in).
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "autonomy/flight_stack.hpp"
#include "mission/command_gate.hpp"

namespace mcq::onboard {

// Onboard's own totals (the summary's counters) and schedules.
struct OnboardCounters {
  double control_gap_max_s = 0.0;
  std::uint64_t control_gaps = 0;
  std::uint64_t scans_not_mapped = 0;
  std::uint64_t stalled_goals = 0;
  std::map<std::string, std::uint64_t> rejected_by_kind;
  bool end_reported = false;  // the mission's end was reported (summary written)
};

// The recorder's schedules on mission time (flight_recorder.hpp).
struct RecorderSchedule {
  double next_map_t_s = 0.0;
  bool snapshots_on = false;
  double start_t_s = 0.0;
  long next_snapshot = 1;
};

struct Checkpoint {
  static constexpr int kFormat = 1;
  std::uint64_t number = 0;  // 1, 2, ... within a log dir (the map file's name)
  double t_s = 0.0;          // the mission-clock stamp of the state
  std::string reason;        // why it was written: "period", "phase", "plan", "end"
  autonomy::FlightStackState stack;
  mission::CommandGateState gate;
  OnboardCounters onboard;
  RecorderSchedule recorder;
  // The newest status and event sequence numbers sent (the ground's
  // store and forward keys its rows by them: a restart goes on after them).
  std::uint32_t last_status_seq = 0;
  std::uint32_t last_event_seq = 0;
  // The map file in the checkpoint folder (empty: none), its size and checksum.
  std::string map_file;
  std::uint64_t map_bytes = 0;
  std::uint64_t map_checksum = 0;
};

// A missing, unreadable or damaged checkpoint; what() names the file.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The text of checkpoint.txt (ends with its checksum line), and back.
// parseCheckpoint throws CheckpointError naming `source` and the key or line.
std::string formatCheckpoint(const Checkpoint& cp);
Checkpoint parseCheckpoint(const std::string& text, const std::string& source);

// FNV-1a, 64 bits: the checksum of the text and of the map file.
std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t h = 14695981039346656037ull);

struct LoadedCheckpoint {
  Checkpoint checkpoint;
  std::string map_path;  // empty: the checkpoint has no map
};

// The checkpoint folder of a log dir.
class CheckpointStore {
 public:
  static constexpr const char* kFolder = "checkpoint";
  static constexpr const char* kStateFile = "checkpoint.txt";

  // `log_dir`/checkpoint (created on the first write).
  explicit CheckpointStore(const std::string& log_dir);
  const std::string& dir() const { return dir_; }
  std::string statePath() const;

  // Writes the map through write_map(path) (empty function: no map), then
  // the state naming it, each atomically; older map files are removed
  // afterwards. The number and the map fields of `cp` are set here. Throws
  // CheckpointError naming the file when a step fails: the previous
  // checkpoint is then still the one read back.
  void write(Checkpoint cp, const std::function<bool(const std::string& path)>& write_map);
  // The newest complete checkpoint; throws CheckpointError naming the file
  // when there is none, it is damaged, or its map is missing or damaged.
  LoadedCheckpoint read() const;
  // The number the next write gets (1 in a fresh folder).
  std::uint64_t nextNumber() const { return next_number_; }
  // Continue a run folder's numbering (after a restart).
  void continueAfter(std::uint64_t number) { next_number_ = number + 1; }

 private:
  std::string dir_;
  std::uint64_t next_number_ = 1;
};

// Writes `text` to path through path + ".tmp", fsync and rename, then
// fsyncs the folder. Throws CheckpointError naming the file.
void writeFileAtomically(const std::string& path, const std::string& text);
// fsync of a file (or folder) by path; false if it cannot be opened or synced.
bool syncPath(const std::string& path);

}  // namespace mcq::onboard
