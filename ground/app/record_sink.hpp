#pragma once
// What `mcq_ground record` does with each sample, without DDS: validates it,
// adds the derived columns, appends it to the run directory's CSV files
// (each row flushed) and tracks the end of the mission. A sample that fails
// validation is counted and becomes an "invalid_sample" event row instead.
// A status or battery sample equal to the one before it, stamped at the same
// mission time, is a re-publication (the flight says it is alive while it
// waits to start; the simulator re-offers its first step until a flight
// answers): it is not a new row, so a run's files do not depend on how long
// the processes waited for each other in wall time.
#include <cstddef>
#include <optional>
#include <string>

#include "app/telemetry.hpp"
#include "report/csv_recorder.hpp"

namespace mcq::ground::app {

inline constexpr const char* kBatteryCsv = "battery.csv";  // t_s, soc, energy_used_J, capacity_J, power_W

class RecordSink {
 public:
  // Creates run_dir and truncates telemetry.csv, events.csv and battery.csv.
  // Throws CsvError naming the file if one cannot be created.
  explicit RecordSink(const std::string& run_dir);
  // append: a recorder restarted on the same run directory. The files are
  // appended to, never truncated, and what they already hold is not written
  // again: the first telemetry rows and flight events the sink would write,
  // as many as the files hold (the statuses and flight events come again
  // from seq 1, asked from the flight's store, so the derived columns and
  // every rule see the same sequence as an unbroken recorder), the sim
  // events up to the number recorded, the battery samples up to the last
  // stamp recorded.
  RecordSink(const std::string& run_dir, bool append);

  void onStatus(const StatusSample& s);
  void onEvent(const EventSample& e);
  void onBattery(const BatterySample& b);
  // A note from the ground itself (source "ground").
  void note(const std::string& severity, const std::string& code, const std::string& text);

  bool missionEnded() const { return end_.ended(); }
  // The flight's own last word, its `mission_end` event, has been recorded.
  bool missionEndEventSeen() const { return mission_end_event_; }
  mission::Phase endPhase() const { return end_.endPhase(); }
  std::size_t statusRows() const { return telemetry_.rows(); }
  std::size_t eventRows() const { return events_.rows(); }
  std::size_t batteryRows() const { return battery_.rows(); }
  std::size_t invalidSamples() const { return invalid_; }
  std::optional<mission::Phase> lastPhase() const { return last_phase_; }

 private:
  void invalid(const char* type, std::uint32_t seq, const std::string& field, double t_s);

  CsvRecorder telemetry_;
  CsvRecorder events_;
  CsvRecorder battery_;
  Derivatives derivatives_;
  MissionEndDetector end_;
  std::size_t invalid_ = 0;
  double last_t_s_ = 0.0;  // stamp of the last valid sample, for ground notes
  std::optional<mission::Phase> last_phase_;
  bool left_idle_ = false;  // a status other than idle has been recorded
  std::optional<StatusSample> last_status_;
  std::optional<BatterySample> last_battery_;
  // append: what the files already hold.
  std::size_t skip_telemetry_ = 0;
  std::size_t skip_flight_events_ = 0;
  std::uint32_t recorded_sim_events_ = 0;
  double recorded_battery_t_s_ = -1e300;
  bool mission_end_event_ = false;
};

// Equal in every field but the sequence number (a re-publication).
bool sameReading(const StatusSample& a, const StatusSample& b);
bool sameReading(const BatterySample& a, const BatterySample& b);

}  // namespace mcq::ground::app
