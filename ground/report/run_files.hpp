#pragma once
// The files of a run directory, shared by the recorder (ground/app), the
// report script (make_report.py) and the tests. Units in the column names.
#include <string>
#include <vector>

#include "report/csv_recorder.hpp"

namespace mcq::ground {

inline constexpr const char* kTelemetryCsv = "telemetry.csv";
inline constexpr const char* kEventsCsv = "events.csv";
inline constexpr const char* kMapPointsCsv = "map_points.csv";  // x_m,y_m,z_m of occupied voxels
inline constexpr const char* kMapXyz = "map.xyz";               // same, "x y z" per line
inline constexpr const char* kReportHtml = "report.html";

// t_s, phase, mission_time_s, x_m, y_m, z_m, vx_m_s, vy_m_s, vz_m_s, yaw_rad,
// forward_speed_m_s, accel_m_s2, yaw_rate_rad_s, battery_soc, energy_used_J,
// power_W, explored_volume_m3, distance_from_base_m, goal_x_m, goal_y_m,
// goal_z_m, frontiers_direct, frontiers_indirect, repositions, rejected_samples
const std::vector<std::string>& telemetryColumns();
// t_s, source, severity, code, text
const std::vector<std::string>& eventColumns();

// One telemetry row (the ground's view of mcq::msg::MissionStatus).
struct TelemetrySample {
  double t_s = 0.0;
  std::string phase;  // mission::toString(Phase)
  double mission_time_s = 0.0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double vx_m_s = 0.0, vy_m_s = 0.0, vz_m_s = 0.0;
  double yaw_rad = 0.0;
  double forward_speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
  double yaw_rate_rad_s = 0.0;
  double battery_soc = 0.0;  // 0..1
  double energy_used_J = 0.0;
  double power_W = 0.0;
  double explored_volume_m3 = 0.0;
  double distance_from_base_m = 0.0;
  double goal_x_m = 0.0, goal_y_m = 0.0, goal_z_m = 0.0;  // nan when no goal
  double frontiers_direct = 0.0, frontiers_indirect = 0.0;
  double repositions = 0.0;
  double rejected_samples = 0.0;
};

struct EventRecord {
  double t_s = 0.0;
  std::string source;    // "flight", "ground", "sim"
  std::string severity;  // "info", "warning", "error"
  std::string code;      // short machine name, e.g. "phase", "plan_rejected"
  std::string text;      // human sentence
};

// The fields of a row in telemetryColumns() / eventColumns() order.
std::vector<std::string> toCsvFields(const TelemetrySample& s);
std::vector<std::string> toCsvFields(const EventRecord& e);

// Recorders with the standard headers in run_dir (created if missing).
CsvRecorder openTelemetryCsv(const std::string& run_dir);
CsvRecorder openEventsCsv(const std::string& run_dir);

}  // namespace mcq::ground
