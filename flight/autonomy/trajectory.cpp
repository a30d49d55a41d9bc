#include "autonomy/trajectory.hpp"

#include <algorithm>

namespace mcq::autonomy {

TrajectorySample sampleTrajectory(const std::vector<mission::TrajectoryPoint>& points,
                                  const Eigen::Vector3d& origin_W, double tau_s) {
  TrajectorySample s;
  if (points.empty()) {
    s.p_W = origin_W;
    s.done = true;
    return s;
  }
  // First point later than tau: the segment [k-1, k] holds tau with t_{k-1} < t_k,
  // so a step (equal times) is passed over and its later point applies at once.
  const auto it = std::upper_bound(points.begin(), points.end(), tau_s,
                                   [](double t, const mission::TrajectoryPoint& p) { return t < p.t_s; });
  if (it == points.begin()) {
    s.p_W = origin_W + points.front().p_H;
    return s;
  }
  if (it == points.end()) {
    s.p_W = origin_W + points.back().p_H;
    s.done = true;
    return s;
  }
  const auto& a = *(it - 1);
  const auto& b = *it;
  const double dt = b.t_s - a.t_s;  // > 0 here
  const double alpha = (tau_s - a.t_s) / dt;
  s.v_W = (b.p_H - a.p_H) / dt;
  s.p_W = origin_W + a.p_H + alpha * (b.p_H - a.p_H);
  return s;
}

}  // namespace mcq::autonomy
