#pragma once
// What the flight sends the ground, kept on board with its sequence number,
// so that a ground that missed some of it (a link outage, a recorder that was
// restarted) can ask for it again (store and forward, docs/ground-link.md).
//
//   status  every MissionStatus sent while a mission is flown or the vehicle
//           is paced, numbered from 1 (the lockstep hold's announcements
//           before the start are not stored: they carry seq 0)
//   events  every flight Event, numbered from 1 (row n of the flight's
//           events.csv is event n)
//
// With a log dir both are also written as they are stored, one flushed row
// each: the statuses to <log dir>/status_log.csv (seq, stamp and every value
// of the status, numbers as the ground writes them: the flight's own record
// of its telemetry), the events to <log dir>/event_log.csv (seq, stamp,
// severity, code, text). A restarted flight (`resume`) reads both back: its
// store holds what the first process sent, its seqs go on after the last
// one, and the files are appended to, never truncated. No DDS, no clock.
#include <cstdint>
#include <deque>
#include <fstream>
#include <string>
#include <vector>

#include "autonomy/flight_types.hpp"

namespace mcq::onboard {

struct DownlinkStoreConfig {
  std::size_t max_statuses = 20000;  // about 2.8 h of status at 2 Hz; older ones are dropped first
  std::size_t max_events = 20000;
  std::string log_dir;               // empty: no status_log.csv, event_log.csv
  bool resume = false;               // a restart: read the logs back and append to them
};

struct StoredStatus {
  std::uint32_t seq = 0;
  autonomy::FlightStatus status;
  std::uint64_t refused_commands = 0;
};

struct StoredEvent {
  std::uint32_t seq = 0;
  double t_s = 0.0;
  std::string code;
  std::string text;
  bool warning = false;
};

class DownlinkStore {
 public:
  explicit DownlinkStore(DownlinkStoreConfig config = {});
  // Stores the status and returns its seq (1, 2, ...).
  std::uint32_t addStatus(const autonomy::FlightStatus& s, std::uint64_t refused_commands);
  std::uint32_t addEvent(double t_s, const std::string& code, const std::string& text, bool warning);

  // The stored samples with first <= seq <= last, in order, at most max_count.
  std::vector<const StoredStatus*> statuses(std::uint32_t first, std::uint32_t last, std::size_t max_count) const;
  std::vector<const StoredEvent*> events(std::uint32_t first, std::uint32_t last, std::size_t max_count) const;
  // The oldest and newest seq held (0, 0: none).
  std::uint32_t firstStatusSeq() const { return status_.empty() ? 0 : status_.front().seq; }
  std::uint32_t lastStatusSeq() const { return status_.empty() ? 0 : status_.back().seq; }
  std::uint32_t firstEventSeq() const { return events_.empty() ? 0 : events_.front().seq; }
  std::uint32_t lastEventSeq() const { return events_.empty() ? 0 : events_.back().seq; }

  // The seqs go on after these at least (a restart: the checkpoint's
  // counters, in case a log was lost).
  void continueAfter(std::uint32_t last_status, std::uint32_t last_event);
  std::uint32_t lastStatusSent() const { return next_status_ - 1; }
  std::uint32_t lastEventSent() const { return next_event_ - 1; }

  static constexpr const char* kStatusLog = "status_log.csv";
  static constexpr const char* kEventLog = "event_log.csv";

 private:
  void reload(const std::string& status_path, const std::string& event_path);

  DownlinkStoreConfig config_;
  std::deque<StoredStatus> status_;
  std::deque<StoredEvent> events_;
  std::uint32_t next_status_ = 1, next_event_ = 1;
  std::ofstream log_;
  std::ofstream events_log_;
};

// One row of status_log.csv for a stored status, and back (false: not a
// complete row). For the store's files and their tests.
std::string statusLogRow(const StoredStatus& s);
bool parseStatusLogRow(const std::string& line, StoredStatus& s);
std::string eventLogRow(const StoredEvent& e);
bool parseEventLogRow(const std::string& line, StoredEvent& e);

}  // namespace mcq::onboard
