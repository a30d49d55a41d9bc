#include "autonomy/execution_gate.hpp"

namespace mcq::autonomy {

std::vector<Eigen::Vector3d> firstSegment(const std::vector<Eigen::Vector3d>& path, double length_m) {
  std::vector<Eigen::Vector3d> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  double left = length_m;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double d = (path[i] - path[i - 1]).norm();
    if (d >= left) {
      if (left > 0.0) out.push_back(path[i - 1] + (path[i] - path[i - 1]) * (left / d));
      return out;
    }
    out.push_back(path[i]);
    left -= d;
  }
  return out;
}

void ExecutionGate::onStep(double t_s, bool en_route, double speed_m_s) {
  if (en_route) {
    arrived_since_s_ = stopped_since_s_ = -1.0;
    return;
  }
  if (arrived_since_s_ < 0.0) arrived_since_s_ = t_s;
  if (stopped_since_s_ < 0.0 && speed_m_s < config_.stop_speed_m_s) stopped_since_s_ = t_s;
}

bool ExecutionGate::admit(bool homing, double scan_t_s) {
  if (!config_.stop_and_plan || homing) return true;
  // Executing: the sampling planner flies its segment to the end before it plans again.
  // Stopped: the plan must come from what the vehicle sees where it stopped,
  // after the planning time (the scan the planner would work on).
  if (stopped_since_s_ >= 0.0 && scan_t_s >= stopped_since_s_ + config_.planning_s) return true;
  ++deferred_;
  return false;
}

}  // namespace mcq::autonomy
