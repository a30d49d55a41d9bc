#include "plan/plan_yaml.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "mission/validate.hpp"
#include "plan/trajectory_yaml.hpp"
#include "plan/yaml_fields.hpp"

namespace mcq::ground {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

void readExploration(detail::MapReader& m, mission::ExplorationParams& e, detail::Report& r) {
  long long n = e.n_neighbours;
  m.integer("n_neighbours", n, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  e.n_neighbours = static_cast<int>(n);
  m.number("known_radius_m", e.known_radius_m);
  // theta may be given in radians (as in the message) or degrees (friendlier).
  if (m.has("fov_h_rad") && m.has("fov_h_deg")) {
    r.add("exploration.fov_h_rad", "give fov_h_rad or fov_h_deg, not both", m.line());
  }
  m.number("fov_h_rad", e.fov_h_rad);
  double deg = 0.0;
  const std::size_t issues_before = r.issues.size();
  m.number("fov_h_deg", deg);
  if (m.has("fov_h_deg") && r.issues.size() == issues_before) {
    e.fov_h_rad = deg * kDegToRad;
    m.alias("fov_h_deg", "exploration.fov_h_rad");
  }
  m.number("height_band_m", e.height_band_m);
  m.number("w_angle", e.w_angle);
  m.number("w_height", e.w_height);
  m.number("w_distance", e.w_distance);
  // How results are flown (flight/autonomy/execution_gate.hpp).
  if (m.has("execution")) {
    std::string mode;
    m.text("execution", mode);
    if (mode == "plan_while_flying") e.stop_and_plan = false;
    else if (mode == "stop_and_plan") e.stop_and_plan = true;
    else if (!mode.empty())
      r.add("exploration.execution", "must be plan_while_flying or stop_and_plan, got '" + mode + "'",
            r.lines.count("exploration.execution") ? r.lines["exploration.execution"] : m.line());
  }
  m.number("stop_planning_s", e.stop_planning_s);
  m.number("stop_segment_m", e.stop_segment_m);
  m.text("strategy", e.strategy);  // checked by validatePlan (docs/baselines.md)
  m.finish();
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string vec(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}
std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

}  // namespace

mission::MissionPlan parsePlanYaml(const std::string& text, const std::string& source, const std::string& base_dir) {
  detail::Report report;
  mission::MissionPlan plan;
  std::vector<detail::PointOrigin> origins;  // of each trajectory point
  int trajectory_line = -1;
  const std::string dir = !base_dir.empty()       ? base_dir
                          : source == "<text>"    ? std::string(".")
                                                  : std::filesystem::path(source).parent_path().string();
  try {
    const auto root = detail::parseDocument(text, report);
    if (root) {
      detail::MapReader top(*root, "", report);
      top.text("plan_id", plan.plan_id, true);
      long long version = 0;
      top.integer("version", version, 0, std::numeric_limits<std::uint32_t>::max(), true);
      plan.version = static_cast<std::uint32_t>(version);
      top.number("time_budget_s", plan.time_budget_s);
      top.number("max_speed_m_s", plan.max_speed_m_s);
      top.number("takeoff_height_m", plan.takeoff_height_m);
      top.number("battery_reserve_frac", plan.battery_reserve_frac);
      top.boolean("home_at_start", plan.home_at_start);
      top.vec3("home_W", plan.home_W);
      if (auto g = top.child("geofence")) {
        g->boolean("enabled", plan.geofence.enabled);
        g->vec3("min_W", plan.geofence.min_W);
        g->vec3("max_W", plan.geofence.max_W);
        g->finish();
      }
      if (auto e = top.child("exploration")) readExploration(*e, plan.exploration, report);
      top.text("world", plan.world);
      top.text("vehicle", plan.vehicle);
      if (top.accept("trajectory")) {
        trajectory_line = report.lines["trajectory"];
        // After max_speed_m_s: the generated shapes check their own peak speed.
        detail::readTrajectory((*root)["trajectory"], trajectory_line, dir, plan.max_speed_m_s, plan, origins, report);
      }
      top.finish();
    }
  } catch (const std::exception& e) {
    // yaml-cpp may throw on odd documents while iterating; never let it escape raw.
    report.add("yaml", std::string("cannot read document: ") + e.what(), -1);
  }
  if (report.issues.empty()) {
    std::vector<Issue> trajectory_issues;
    for (auto& issue : mission::validatePlan(plan)) {
      if (issue.field.rfind("trajectory", 0) == 0) {
        trajectory_issues.push_back(issue);
        continue;
      }
      const auto it = report.lines.find(issue.field);
      if (it != report.lines.end()) issue.line = it->second;
      report.issues.push_back(issue);
    }
    for (auto& issue : detail::mapTrajectoryIssues(trajectory_issues, origins, trajectory_line))
      report.issues.push_back(issue);
  }
  if (!report.issues.empty()) throw PlanError(source, std::move(report.issues));
  return plan;
}

mission::MissionPlan loadPlanYaml(const std::string& path) {
  detail::Report report;
  const auto text = detail::readSmallFile(path, report);
  if (!text) throw PlanError(path, std::move(report.issues));
  return parsePlanYaml(*text, path);
}

std::string planToYaml(const mission::MissionPlan& p) {
  std::ostringstream y;
  const auto& e = p.exploration;
  y << "plan_id: " << quoted(p.plan_id) << "\n"
    << "version: " << p.version << "\n"
    << "time_budget_s: " << num(p.time_budget_s) << "\n"
    << "max_speed_m_s: " << num(p.max_speed_m_s) << "\n"
    << "takeoff_height_m: " << num(p.takeoff_height_m) << "\n"
    << "battery_reserve_frac: " << num(p.battery_reserve_frac) << "\n"
    << "home_at_start: " << (p.home_at_start ? "true" : "false") << "\n"
    << "home_W: " << vec(p.home_W) << "\n"
    << "geofence:\n"
    << "  enabled: " << (p.geofence.enabled ? "true" : "false") << "\n"
    << "  min_W: " << vec(p.geofence.min_W) << "\n"
    << "  max_W: " << vec(p.geofence.max_W) << "\n"
    << "exploration:\n"
    << "  n_neighbours: " << e.n_neighbours << "\n"
    << "  known_radius_m: " << num(e.known_radius_m) << "\n"
    << "  fov_h_rad: " << num(e.fov_h_rad) << "\n"
    << "  height_band_m: " << num(e.height_band_m) << "\n"
    << "  w_angle: " << num(e.w_angle) << "\n"
    << "  w_height: " << num(e.w_height) << "\n"
    << "  w_distance: " << num(e.w_distance) << "\n"
    << "  execution: " << (e.stop_and_plan ? "stop_and_plan" : "plan_while_flying") << "\n"
    << "  stop_planning_s: " << num(e.stop_planning_s) << "\n"
    << "  stop_segment_m: " << num(e.stop_segment_m) << "\n"
    << "  strategy: " << e.strategy << "\n"
    << "world: " << quoted(p.world) << "\n"
    << "vehicle: " << quoted(p.vehicle) << "\n";
  if (!p.trajectory.empty()) {
    y << "trajectory:\n  - points:\n";
    for (const auto& q : p.trajectory) {
      y << "      - {t_s: " << num(q.t_s) << ", p_H: " << vec(q.p_H);
      if (q.has_yaw) y << ", yaw_rad: " << num(q.yaw_rad);  // radians: exact round trip
      y << "}\n";
    }
  }
  return y.str();
}

}  // namespace mcq::ground
