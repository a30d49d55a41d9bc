#pragma once
// Follows a D*+ path with a carrot: the reference point lies a look-ahead
// distance along the path ahead of the vehicle's projection on it, so the
// vehicle keeps moving while the next plan is computed (plan while flying).

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace mcq::autonomy {

struct PathFollowerConfig {
  double lookahead_m = 2.0;        // carrot distance along the path, m
  double goal_reached_m = 1.0;     // within this of the last waypoint: arrived, m
};

class PathFollower {
 public:
  explicit PathFollower(const PathFollowerConfig& config = {}) : config_(config) {}

  // A new path; the vehicle's progress along it restarts at the segment
  // closest to p_W.
  void setPath(const std::vector<Eigen::Vector3d>& waypoints_W, const Eigen::Vector3d& p_W);
  void clear() { path_.clear(); }
  bool hasPath() const { return !path_.empty(); }

  // The carrot for position p_W; advances the progress monotonically.
  Eigen::Vector3d carrot(const Eigen::Vector3d& p_W);
  // Unit direction of the path at the carrot (zero without a path).
  Eigen::Vector3d direction() const { return direction_; }
  bool arrived(const Eigen::Vector3d& p_W) const;
  const Eigen::Vector3d& goal() const { return path_.back(); }
  // Path length left from p_W, m; the sum stops once it reaches at_most_m
  // (the control loop asks "at least this much left?" every step).
  double remainingLength_m(const Eigen::Vector3d& p_W,
                           double at_most_m = std::numeric_limits<double>::infinity()) const;

 private:
  PathFollowerConfig config_;
  std::vector<Eigen::Vector3d> path_;
  std::size_t segment_ = 0;  // index of the segment [segment_, segment_+1] the vehicle is on
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
};

}  // namespace mcq::autonomy
