#pragma once
// Progress watch on the goal being flown (direct frontier or re-position).
//
// A goal the planner can reach may still be one the vehicle cannot get to:
// the D*+ path ends at the nearest traversable cell, while the artificial
// potential field keeps the vehicle further from the walls than the
// planner's clearance. A frontier right under the vehicle, in the VLP-16's
// vertical blind zone (+-15 deg), is never seen however long the vehicle
// hovers over it. Seen in the demo: a re-position goal 0.39 m
// above the floor, the vehicle held 1.7 m above it by the APF, 0.2 m outside
// the re-position's reached radius, hovering there for 19 s until the energy
// rule sent it home; the 19 s of near-zero speed also priced the way home
// 1.4x too slow. So a goal towards which the vehicle has not come
// progress_m closer for stall_s is given up (set aside like a goal the
// planner refuses, until the map around it changes).
//
// Time and distances are arguments; no clock.

namespace mcq::autonomy {

struct GoalProgressConfig {
  double stall_s = 8.0;      // no progress for this long: stalled, s (0 disables)
  double progress_m = 0.5;   // progress means coming this much closer, m
};

class GoalProgress {
 public:
  explicit GoalProgress(const GoalProgressConfig& config = {}) : config_(config) {}

  // A new goal, distance_m away at t_s.
  void start(double t_s, double distance_m) {
    best_m_ = distance_m;
    since_t_s_ = t_s;
    active_ = true;
  }
  void stop() { active_ = false; }
  bool active() const { return active_; }

  // The distance to the goal at t_s; true when the goal has stalled (no
  // progress_m of progress for stall_s). Non-finite input counts as no progress.
  bool stalled(double t_s, double distance_m) {
    if (!active_ || config_.stall_s <= 0) return false;
    if (distance_m <= best_m_ - config_.progress_m) {
      best_m_ = distance_m;
      since_t_s_ = t_s;
      return false;
    }
    return t_s - since_t_s_ >= config_.stall_s;
  }

 private:
  GoalProgressConfig config_;
  double best_m_ = 0.0;
  double since_t_s_ = 0.0;
  bool active_ = false;
};

}  // namespace mcq::autonomy
