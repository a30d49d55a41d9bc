#include "app/record_sink.hpp"

#include <cmath>
#include <filesystem>

#include "report/run_files.hpp"

namespace mcq::ground::app {

namespace {
CsvRecorder openBattery(const std::string& run_dir) {
  return CsvRecorder((std::filesystem::path(run_dir) / kBatteryCsv).string(),
                     {"t_s", "soc", "energy_used_J", "capacity_J", "power_W"});
}
}  // namespace

RecordSink::RecordSink(const std::string& run_dir)
    : telemetry_(openTelemetryCsv(run_dir)),
      events_(openEventsCsv(run_dir)),
      battery_(openBattery(run_dir)) {}

void RecordSink::invalid(const char* type, std::uint32_t seq, const std::string& field, double t_s) {
  ++invalid_;
  const std::string text = std::string(type) + (seq ? " seq " + std::to_string(seq) : "") +
                           " refused: field " + field + " is not a valid number";
  events_.append(toCsvFields(EventRecord{std::isfinite(t_s) ? t_s : last_t_s_, "ground", "warning",
                                         "invalid_sample", text}));
}

void RecordSink::onStatus(const StatusSample& s) {
  if (auto bad = firstInvalidField(s)) {
    invalid("MissionStatus", s.seq, *bad, s.t_s);
    return;
  }
  last_t_s_ = s.t_s;
  last_phase_ = s.phase;
  telemetry_.append(toCsvFields(toTelemetry(s, derivatives_.update(s))));
  end_.update(s.phase);
}

void RecordSink::onEvent(const EventSample& e) {
  if (!std::isfinite(e.t_s)) {
    invalid("Event", e.seq, "stamp", e.t_s);
    return;
  }
  events_.append(toCsvFields(toRecord(e)));
}

void RecordSink::onBattery(const BatterySample& b) {
  if (auto bad = firstInvalidField(b)) {
    invalid("BatteryState", 0, *bad, b.t_s);
    return;
  }
  battery_.append(std::vector<double>{b.t_s, b.soc, b.energy_used_J, b.capacity_J, b.power_W});
}

void RecordSink::note(const std::string& severity, const std::string& code, const std::string& text) {
  events_.append(toCsvFields(EventRecord{last_t_s_, "ground", severity, code, text}));
}

}  // namespace mcq::ground::app
