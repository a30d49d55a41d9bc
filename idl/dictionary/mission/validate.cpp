#include "mission/validate.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace mcq::mission {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

class Checker {
 public:
  explicit Checker(std::vector<PlanIssue>& out) : out_(out) {}

  void add(const std::string& field, const std::string& msg) { out_.push_back({field, msg, -1}); }

  // Finite and lo < v <= hi (open below) or lo <= v <= hi (closed).
  bool range(const std::string& field, double v, double lo, double hi, bool open_lo,
             const char* unit) {
    if (!std::isfinite(v)) {
      add(field, "must be a finite number, got " + num(v));
      return false;
    }
    const bool ok_lo = open_lo ? v > lo : v >= lo;
    if (!ok_lo || v > hi) {
      add(field, "must be in " + std::string(open_lo ? "(" : "[") + num(lo) + ", " + num(hi) +
                     "] " + unit + ", got " + num(v));
      return false;
    }
    return true;
  }

  bool within(const std::string& field, const Eigen::Vector3d& v, double max_abs) {
    if (v.cwiseAbs().maxCoeff() > max_abs) {
      add(field, "every coordinate must be within +-" + num(max_abs) + " m, got [" + num(v.x()) + ", " +
                     num(v.y()) + ", " + num(v.z()) + "]");
      return false;
    }
    return true;
  }

  bool finite3(const std::string& field, const Eigen::Vector3d& v) {
    if (!v.allFinite()) {
      add(field, "must contain finite numbers, got [" + num(v.x()) + ", " + num(v.y()) + ", " +
                     num(v.z()) + "]");
      return false;
    }
    return true;
  }

 private:
  std::vector<PlanIssue>& out_;
};

// A trajectory plan (docs/mission.md): times from 0, non-decreasing, within
// the time budget; offsets finite; no timed segment faster than the plan's
// speed limit (a step, two points at one time, is flown under that limit by
// the controller's speed profile).
void validateTrajectory(const MissionPlan& p, Checker& c) {
  const auto& tr = p.trajectory;
  if (tr.size() > kMaxTrajectoryPoints) {
    c.add("trajectory", "at most " + std::to_string(kMaxTrajectoryPoints) + " points, got " + std::to_string(tr.size()));
    return;
  }
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const std::string f = "trajectory[" + std::to_string(i) + "]";
    if (!c.range(f + ".t_s", tr[i].t_s, 0.0, p.time_budget_s, false, "s (0 to the time budget)")) continue;
    if (!c.finite3(f + ".p_H", tr[i].p_H)) continue;
    if (tr[i].p_H.cwiseAbs().maxCoeff() > kMaxTrajectoryOffset_m) {
      c.add(f + ".p_H", "must be within " + num(kMaxTrajectoryOffset_m) + " m of the hover point");
      continue;
    }
    if (tr[i].has_yaw && !std::isfinite(tr[i].yaw_rad)) {
      c.add(f + ".yaw_rad", "must be a finite number, got " + num(tr[i].yaw_rad));
      continue;
    }
    if (i == 0 || !std::isfinite(tr[i - 1].t_s) || !tr[i - 1].p_H.allFinite()) continue;
    const double dt = tr[i].t_s - tr[i - 1].t_s;
    if (dt < 0.0) {
      c.add(f + ".t_s", "must not be before the previous point's (" + num(tr[i - 1].t_s) + " s), got " + num(tr[i].t_s));
    } else if (dt > 0.0) {
      const double v = (tr[i].p_H - tr[i - 1].p_H).norm() / dt;
      if (std::isfinite(p.max_speed_m_s) && v > p.max_speed_m_s * (1.0 + 1e-9))
        c.add(f, "segment from the previous point needs " + num(v) + " m/s, above max_speed_m_s " +
                     num(p.max_speed_m_s));
      // Heading turned the shorter way round between two points that give one.
      if (tr[i].has_yaw && tr[i - 1].has_yaw && std::isfinite(tr[i - 1].yaw_rad)) {
        const double d = std::remainder(tr[i].yaw_rad - tr[i - 1].yaw_rad, 2.0 * 3.14159265358979323846);
        const double w = std::fabs(d) / dt;
        if (w > kMaxTrajectoryYawRate_rad_s * (1.0 + 1e-9))
          c.add(f + ".yaw_rad", "heading change from the previous point needs " + num(w) +
                                    " rad/s, above the yaw rate limit " + num(kMaxTrajectoryYawRate_rad_s) + " rad/s");
      }
    }
  }
}

}  // namespace

std::vector<PlanIssue> validatePlan(const MissionPlan& p) {
  std::vector<PlanIssue> issues;
  Checker c(issues);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

  if (p.plan_id.empty()) c.add("plan_id", "must not be empty");
  c.range("time_budget_s", p.time_budget_s, 0.0, kMaxTimeBudget_s, true, "s");
  c.range("max_speed_m_s", p.max_speed_m_s, 0.0, kMaxSpeed_m_s, true, "m/s");
  c.range("takeoff_height_m", p.takeoff_height_m, 0.0, kMaxTakeoffHeight_m, true, "m");
  c.range("battery_reserve_frac", p.battery_reserve_frac, 0.0, kMaxReserveFrac, false, "");

  const ExplorationParams& e = p.exploration;
  if (e.n_neighbours < 1 || e.n_neighbours > 26)
    c.add("exploration.n_neighbours", "must be in [1, 26], got " + std::to_string(e.n_neighbours));
  c.range("exploration.known_radius_m", e.known_radius_m, 0.0, kInf, true, "m");
  // Exactly the explorer's bound (fov_theta_rad <= 2 pi): 360 deg converts to
  // 2 pi exactly; anything above is refused here, not by the flight's worker.
  c.range("exploration.fov_h_rad", e.fov_h_rad, 0.0, kTwoPi, true, "rad");
  c.range("exploration.height_band_m", e.height_band_m, 0.0, kInf, true, "m");
  const bool wa = c.range("exploration.w_angle", e.w_angle, 0.0, kInf, false, "");
  const bool wh = c.range("exploration.w_height", e.w_height, 0.0, kInf, false, "");
  const bool wd = c.range("exploration.w_distance", e.w_distance, 0.0, kInf, false, "");
  if (wa && wh && wd && e.w_angle == 0.0 && e.w_height == 0.0 && e.w_distance == 0.0)
    c.add("exploration", "weights w_angle, w_height, w_distance must not all be zero (Eq. 3 cost)");
  c.range("exploration.stop_planning_s", e.stop_planning_s, 0.0, kMaxStopPlanning_s, false, "s");
  c.range("exploration.stop_segment_m", e.stop_segment_m, 0.0, 1000.0, true, "m");
  if (!knownStrategy(e.strategy))
    c.add("exploration.strategy", std::string("must be ") + kStrategyIncremental + ", " + kStrategyNearest + " or " +
                                      kStrategyGraph + ", got '" + e.strategy + "'");

  // Positions within kMaxCoordinate_m of the origin: the flight refuses
  // estimates farther away, and energy and path figures stay finite.
  const bool home_ok = c.finite3("home_W", p.home_W) && c.within("home_W", p.home_W, kMaxCoordinate_m);
  const bool min_ok = c.finite3("geofence.min_W", p.geofence.min_W) &&
                      c.within("geofence.min_W", p.geofence.min_W, kMaxCoordinate_m);
  const bool max_ok = c.finite3("geofence.max_W", p.geofence.max_W) &&
                      c.within("geofence.max_W", p.geofence.max_W, kMaxCoordinate_m);
  if (p.geofence.enabled && min_ok && max_ok) {
    if (!(p.geofence.min_W.array() < p.geofence.max_W.array()).all()) {
      c.add("geofence", "min_W must be below max_W on every axis");
    } else if (home_ok && !p.home_at_start && !p.geofence.contains(p.home_W)) {
      c.add("home_W", "lies outside the geofence");
    }
  }
  validateTrajectory(p, c);
  return issues;
}

std::string formatIssues(const std::vector<PlanIssue>& issues) {
  std::string s;
  for (const auto& i : issues) {
    if (!s.empty()) s += "; ";
    if (i.line > 0) s += "line " + std::to_string(i.line) + ": ";
    s += i.field + ": " + i.message;
  }
  return s;
}

}  // namespace mcq::mission
