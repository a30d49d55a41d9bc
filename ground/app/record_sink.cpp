#include "app/record_sink.hpp"

#include <cmath>
#include <filesystem>

#include "report/csv_reader.hpp"
#include "report/run_files.hpp"

namespace mcq::ground::app {

namespace {
const std::vector<std::string> kBatteryColumns{"t_s", "soc", "energy_used_J", "capacity_J", "power_W"};
std::string inRun(const std::string& run_dir, const char* name) {
  return (std::filesystem::path(run_dir) / name).string();
}
CsvRecorder openBattery(const std::string& run_dir) { return CsvRecorder(inRun(run_dir, kBatteryCsv), kBatteryColumns); }
}  // namespace

RecordSink::RecordSink(const std::string& run_dir)
    : telemetry_(openTelemetryCsv(run_dir)),
      events_(openEventsCsv(run_dir)),
      battery_(openBattery(run_dir)) {}

RecordSink::RecordSink(const std::string& run_dir, bool append)
    : telemetry_(append ? CsvRecorder::appendTo(inRun(run_dir, kTelemetryCsv), telemetryColumns())
                        : openTelemetryCsv(run_dir)),
      events_(append ? CsvRecorder::appendTo(inRun(run_dir, kEventsCsv), eventColumns()) : openEventsCsv(run_dir)),
      battery_(append ? CsvRecorder::appendTo(inRun(run_dir, kBatteryCsv), kBatteryColumns)
                      : openBattery(run_dir)) {
  if (!append) return;
  skip_telemetry_ = telemetry_.rows();
  const CsvTable ev = readCsvFile(events_.path());
  const auto source = ev.column("source");
  for (const auto& row : ev.rows) {
    if (!source || *source >= row.size()) continue;
    if (row[*source] == "flight") ++skip_flight_events_;
    else if (row[*source] == "sim") ++recorded_sim_events_;
  }
  const CsvTable bat = readCsvFile(battery_.path());
  if (!bat.rows.empty() && !bat.rows.back().empty()) {
    try {
      recorded_battery_t_s_ = std::stod(bat.rows.back()[0]);
    } catch (const std::exception&) {
      // a cut row: every battery sample is taken
    }
  }
  const CsvTable tel = readCsvFile(telemetry_.path());
  if (!tel.rows.empty() && !tel.rows.back().empty()) {
    try {
      last_t_s_ = std::stod(tel.rows.back()[0]);
    } catch (const std::exception&) {
    }
  }
}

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
  if (last_status_ && sameReading(*last_status_, s)) return;
  // Before the start the vehicle idles at its held first step and re-announces
  // itself; what those announcements carry depends on when the plan arrived,
  // so they are not the mission's record: telemetry starts with the first
  // status that is not idle.
  if (!left_idle_ && s.phase == mission::Phase::Idle) {
    last_t_s_ = s.t_s;
    end_.update(s.phase);
    return;
  }
  left_idle_ = true;
  last_status_ = s;
  last_t_s_ = s.t_s;
  last_phase_ = s.phase;
  const auto d = derivatives_.update(s);
  if (skip_telemetry_ > 0) --skip_telemetry_;  // already in the file
  else telemetry_.append(toCsvFields(toTelemetry(s, d)));
  end_.update(s.phase);
}

void RecordSink::onEvent(const EventSample& e) {
  if (!std::isfinite(e.t_s)) {
    invalid("Event", e.seq, "stamp", e.t_s);
    return;
  }
  if (e.source == "flight" && skip_flight_events_ > 0) {
    --skip_flight_events_;  // already in the file
    return;
  }
  if (e.source == "sim" && e.seq <= recorded_sim_events_) return;
  if (e.source == "flight" && e.code == "mission_end") mission_end_event_ = true;
  events_.append(toCsvFields(toRecord(e)));
}

void RecordSink::onBattery(const BatterySample& b) {
  if (auto bad = firstInvalidField(b)) {
    invalid("BatteryState", 0, *bad, b.t_s);
    return;
  }
  if (last_battery_ && sameReading(*last_battery_, b)) return;
  if (b.t_s <= recorded_battery_t_s_) return;  // append: already in the file
  last_battery_ = b;
  battery_.append(std::vector<double>{b.t_s, b.soc, b.energy_used_J, b.capacity_J, b.power_W});
}

void RecordSink::note(const std::string& severity, const std::string& code, const std::string& text) {
  events_.append(toCsvFields(EventRecord{last_t_s_, "ground", severity, code, text}));
}

namespace {
// Equal, with NaN equal to NaN (an unset field is NaN in both copies).
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
bool same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same(a.x(), b.x()) && same(a.y(), b.y()) && same(a.z(), b.z());
}
}  // namespace

bool sameReading(const StatusSample& a, const StatusSample& b) {
  return same(a.t_s, b.t_s) && a.phase == b.phase && a.plan_id == b.plan_id && a.plan_version == b.plan_version &&
         same(a.mission_time_s, b.mission_time_s) && same(a.time_budget_s, b.time_budget_s) &&
         same(a.battery_soc, b.battery_soc) && same(a.energy_used_J, b.energy_used_J) &&
         same(a.power_W, b.power_W) && same(a.energy_to_home_J, b.energy_to_home_J) &&
         same(a.explored_volume_m3, b.explored_volume_m3) && same(a.distance_from_base_m, b.distance_from_base_m) &&
         a.goal_valid == b.goal_valid && same(a.goal_W, b.goal_W) && a.goal_kind == b.goal_kind &&
         same(a.p_W, b.p_W) && same(a.v_W, b.v_W) && same(a.yaw_rad, b.yaw_rad) &&
         same(a.forward_speed_m_s, b.forward_speed_m_s) && a.frontiers_direct == b.frontiers_direct &&
         a.frontiers_indirect == b.frontiers_indirect && a.repositions == b.repositions &&
         a.rejected_samples == b.rejected_samples && same(a.near_hover_frac, b.near_hover_frac) &&
         a.reason == b.reason;
}

bool sameReading(const BatterySample& a, const BatterySample& b) {
  return same(a.t_s, b.t_s) && same(a.soc, b.soc) && same(a.energy_used_J, b.energy_used_J) &&
         same(a.capacity_J, b.capacity_J) && same(a.power_W, b.power_W);
}

}  // namespace mcq::ground::app
