#include "autonomy/path_follower.hpp"

#include <algorithm>
#include <limits>

namespace mcq::autonomy {

namespace {
// Parameter in [0,1] of the point of segment [a,b] closest to p.
double project(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 < 1e-12) return 0.0;
  return std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
}
}  // namespace

void PathFollower::setPath(const std::vector<Eigen::Vector3d>& waypoints_W, const Eigen::Vector3d& p_W) {
  path_ = waypoints_W;
  segment_ = 0;
  if (path_.size() < 2) return;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
    const double t = project(path_[i], path_[i + 1], p_W);
    const double d = (path_[i] + t * (path_[i + 1] - path_[i]) - p_W).squaredNorm();
    if (d < best) {
      best = d;
      segment_ = i;
    }
  }
}

Eigen::Vector3d PathFollower::carrot(const Eigen::Vector3d& p_W) {
  if (path_.empty()) return p_W;
  if (path_.size() == 1) {
    direction_ = (path_[0] - p_W).normalized();
    return path_[0];
  }
  // Advance the segment while the vehicle is past its end (monotonic progress).
  while (segment_ + 2 < path_.size() &&
         project(path_[segment_], path_[segment_ + 1], p_W) >= 1.0 - 1e-9)
    ++segment_;
  const double t = project(path_[segment_], path_[segment_ + 1], p_W);
  Eigen::Vector3d point = path_[segment_] + t * (path_[segment_ + 1] - path_[segment_]);
  double left = config_.lookahead_m;
  std::size_t i = segment_;
  while (left > 0.0 && i + 1 < path_.size()) {
    const Eigen::Vector3d to_next = path_[i + 1] - point;
    const double len = to_next.norm();
    if (len >= left) {
      direction_ = to_next / len;
      return point + direction_ * left;
    }
    if (len > 1e-9) direction_ = to_next / len;
    left -= len;
    point = path_[i + 1];
    ++i;
  }
  return path_.back();
}

bool PathFollower::arrived(const Eigen::Vector3d& p_W) const {
  return !path_.empty() && (path_.back() - p_W).norm() < config_.goal_reached_m;
}

double PathFollower::remainingLength_m(const Eigen::Vector3d& p_W, double at_most_m) const {
  if (path_.empty()) return 0.0;
  double len = (path_[std::min(segment_ + 1, path_.size() - 1)] - p_W).norm();
  for (std::size_t i = segment_ + 1; i + 1 < path_.size() && len < at_most_m; ++i)
    len += (path_[i + 1] - path_[i]).norm();
  return len;
}

}  // namespace mcq::autonomy
