#include "autonomy/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace mcq::autonomy {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
}

std::vector<double> resolveTrajectoryYaw(const std::vector<mission::TrajectoryPoint>& points,
                                         double initial_yaw_rad) {
  std::vector<double> yaw(points.size());
  double y = initial_yaw_rad;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].has_yaw && std::isfinite(points[i].yaw_rad)) y = points[i].yaw_rad;
    yaw[i] = y;
  }
  return yaw;
}

TrajectorySample sampleTrajectory(const std::vector<mission::TrajectoryPoint>& points,
                                  const Eigen::Vector3d& origin_W, double tau_s,
                                  const std::vector<double>* yaw_rad) {
  TrajectorySample s;
  if (points.empty()) {
    s.p_W = origin_W;
    s.done = true;
    return s;
  }
  const bool with_yaw = yaw_rad != nullptr && yaw_rad->size() == points.size();
  // First point later than tau: the segment [k-1, k] holds tau with t_{k-1} < t_k,
  // so a step (equal times) is passed over and its later point applies at once.
  const auto it = std::upper_bound(points.begin(), points.end(), tau_s,
                                   [](double t, const mission::TrajectoryPoint& p) { return t < p.t_s; });
  if (it == points.begin()) {
    s.p_W = origin_W + points.front().p_H;
    if (with_yaw) s.yaw_rad = yaw_rad->front();
    return s;
  }
  if (it == points.end()) {
    s.p_W = origin_W + points.back().p_H;
    if (with_yaw) s.yaw_rad = yaw_rad->back();
    s.done = true;
    return s;
  }
  const auto k = static_cast<std::size_t>(it - points.begin());
  const auto& a = points[k - 1];
  const auto& b = points[k];
  const double dt = b.t_s - a.t_s;  // > 0 here
  const double alpha = (tau_s - a.t_s) / dt;
  s.v_W = (b.p_H - a.p_H) / dt;
  s.p_W = origin_W + a.p_H + alpha * (b.p_H - a.p_H);
  if (with_yaw) {
    const double ya = (*yaw_rad)[k - 1];
    s.yaw_rad = ya + alpha * std::remainder((*yaw_rad)[k] - ya, kTwoPi);
  }
  return s;
}

}  // namespace mcq::autonomy
