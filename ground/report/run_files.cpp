#include "report/run_files.hpp"

#include <filesystem>

namespace mcq::ground {

const std::vector<std::string>& telemetryColumns() {
  static const std::vector<std::string> c{
      "t_s",          "phase",          "mission_time_s",     "x_m",
      "y_m",          "z_m",            "vx_m_s",             "vy_m_s",
      "vz_m_s",       "yaw_rad",        "forward_speed_m_s",  "accel_m_s2",
      "yaw_rate_rad_s", "battery_soc",  "energy_used_J",      "power_W",
      "explored_volume_m3", "distance_from_base_m", "goal_x_m", "goal_y_m",
      "goal_z_m",     "frontiers_direct", "frontiers_indirect", "repositions",
      "rejected_samples"};
  return c;
}

const std::vector<std::string>& eventColumns() {
  static const std::vector<std::string> c{"t_s", "source", "severity", "code", "text"};
  return c;
}

std::vector<std::string> toCsvFields(const TelemetrySample& s) {
  auto n = [](double v) { return CsvRecorder::formatNumber(v); };
  return {n(s.t_s),
          s.phase,
          n(s.mission_time_s),
          n(s.x_m),
          n(s.y_m),
          n(s.z_m),
          n(s.vx_m_s),
          n(s.vy_m_s),
          n(s.vz_m_s),
          n(s.yaw_rad),
          n(s.forward_speed_m_s),
          n(s.accel_m_s2),
          n(s.yaw_rate_rad_s),
          n(s.battery_soc),
          n(s.energy_used_J),
          n(s.power_W),
          n(s.explored_volume_m3),
          n(s.distance_from_base_m),
          n(s.goal_x_m),
          n(s.goal_y_m),
          n(s.goal_z_m),
          n(s.frontiers_direct),
          n(s.frontiers_indirect),
          n(s.repositions),
          n(s.rejected_samples)};
}

std::vector<std::string> toCsvFields(const EventRecord& e) {
  return {CsvRecorder::formatNumber(e.t_s), e.source, e.severity, e.code, e.text};
}

namespace {
std::string inDir(const std::string& run_dir, const char* name) {
  std::error_code ec;
  std::filesystem::create_directories(run_dir, ec);  // failure shows up as CsvError below
  return (std::filesystem::path(run_dir) / name).string();
}
}  // namespace

CsvRecorder openTelemetryCsv(const std::string& run_dir) {
  return CsvRecorder(inDir(run_dir, kTelemetryCsv), telemetryColumns());
}

CsvRecorder openEventsCsv(const std::string& run_dir) {
  return CsvRecorder(inDir(run_dir, kEventsCsv), eventColumns());
}

}  // namespace mcq::ground
