#pragma once
// The reference of a trajectory plan (docs/mission.md, "Trajectory plans"):
// linear between the plan's timed points, with its velocity fed forward to
// the NMPC; two points at one time make a step.

#include <vector>

#include <Eigen/Core>

#include "mission/plan.hpp"

namespace mcq::autonomy {

struct TrajectorySample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;  // heading reference (only with resolved headings)
  bool done = false;  // tau is at or past the last point
};

// The heading of every point: its own, else the previous point's, the first
// ones initial_yaw_rad (the heading held when the trajectory began). Computed
// once when the trajectory starts.
std::vector<double> resolveTrajectoryYaw(const std::vector<mission::TrajectoryPoint>& points,
                                         double initial_yaw_rad);

// The reference at tau_s (s since the trajectory began) for offsets taken
// from origin_W (the hover point). Before the first point: the first point;
// after the last: the last, at rest. An empty trajectory gives origin_W, done.
// With yaw_rad (resolveTrajectoryYaw of the same points) the heading is
// interpolated the shorter way round, like the position; without, yaw_rad is 0.
TrajectorySample sampleTrajectory(const std::vector<mission::TrajectoryPoint>& points,
                                  const Eigen::Vector3d& origin_W, double tau_s,
                                  const std::vector<double>* yaw_rad = nullptr);

}  // namespace mcq::autonomy
