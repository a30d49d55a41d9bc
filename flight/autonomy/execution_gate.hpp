#pragma once
// How exploration results are executed: the paper's way, planning while
// flying (every new goal and path replaces the current one as soon as it is
// computed, Sec. "Incremental Frontiers Based Exploration"), or the
// explore-stop-plan cycle of sampling planners such as GBPlanner
// (Plan -> Execute -> Stop -> Plan, Sec. 7 "Lava Tube Simulated Exploration
// Mission": they "iteratively plan
// short yet safe segmented paths"), kept as a baseline to compare against:
// the first segment_m of a path is flown to its end, the vehicle stops (its
// speed below stop_speed_m_s: coming from 0.8 m/s that takes about a second
// after the end is reached), and only a result computed from a scan taken
// planning_s after it stopped sends it on. Everything else (map, frontiers, D*+) is the same, so a
// comparison of the two isolates what planning on the move is worth.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace mcq::autonomy {

struct ExecutionGateConfig {
  bool stop_and_plan = false;  // false: plan while flying (the paper)
  double planning_s = 2.0;     // stop-and-plan: time stopped before a new plan is taken, s
  double segment_m = 5.0;      // stop-and-plan: length of path flown per plan, m
  double stop_speed_m_s = 0.1; // stop-and-plan: "stopped" below this speed (the near-hover bound)
};

// The first `length_m` of a polyline (the cut point interpolated); the whole
// path if it is shorter.
std::vector<Eigen::Vector3d> firstSegment(const std::vector<Eigen::Vector3d>& path, double length_m);

class ExecutionGate {
 public:
  explicit ExecutionGate(const ExecutionGateConfig& config = {}) : config_(config) {}

  // Once per control step: en_route = flying an exploration goal (direct or
  // re-position) that is not reached yet; speed = the vehicle's, m/s.
  void onStep(double t_s, bool en_route, double speed_m_s);
  // Whether an exploration result from the scan at scan_t_s may replace the
  // current goal. Homing results always pass (the way home is never held up).
  bool admit(bool homing, double scan_t_s);
  // The vehicle reached its goal at this time (en route no more); -1 while en route.
  double arrivedSince() const { return arrived_since_s_; }
  // Since then, it came to a stop (speed below stop_speed_m_s) at this time; -1 not yet.
  double stoppedSince() const { return stopped_since_s_; }
  // Stop-and-plan only: whether the vehicle should hold where it is (from the
  // arrival on: it brakes, then stays for the planning time).
  bool holdsPosition() const { return config_.stop_and_plan && arrived_since_s_ >= 0.0; }
  std::uint64_t deferred() const { return deferred_; }  // results not taken
  const ExecutionGateConfig& config() const { return config_; }

 private:
  ExecutionGateConfig config_;
  double arrived_since_s_ = 0.0;  // on the ground, stopped, at the start of a mission
  double stopped_since_s_ = 0.0;
  std::uint64_t deferred_ = 0;
};

}  // namespace mcq::autonomy
