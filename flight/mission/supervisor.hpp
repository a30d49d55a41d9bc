#pragma once
// The mission state machine of the flight stack. Pure: time comes in as
// arguments, no clock, no threads. The flight process calls offerPlan() and
// command() when the ground sends something, update() every control step,
// and publishes phase()/missionTime_s()/lastReason() in its status.
//
//   Idle --start--> TakeOff --height reached--> Explore <--> Reposition
//   Explore/Reposition --time budget | energy | no frontier | geofence | home cmd--> Homing
//   Homing --at home--> Landing --landed--> Landed
//   any airborne --pause--> Paused --resume--> previous phase
//   any airborne --abort--> Aborted (land in place, stay down)
//   any airborne --estimate/scans lost--> Failsafe (hold) --restored--> previous
//                                                    --lasts--> Landing (in place)
//   (estimate lost: 5 s by default, the hold is dead-reckoned; scans lost: 10 s)
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mission/command.hpp"
#include "mission/plan.hpp"
#include "mission/validate.hpp"

namespace mcq::mission {

struct SupervisorConfig {
  double battery_capacity_J = 5.4e5;  // usable battery energy (150 Wh), J; reserve = frac * this
  double home_radius_m = 0.75;        // horizontal distance to home counted as "at home", m
  double energy_lookahead_s = 2.0;    // homing starts if energy would cross the limit within this, s
  double no_frontier_confirm_s = 2.0; // "no reachable frontier" must persist this long, s
  double failsafe_enter_after_s = 0.5;  // estimate/scans lost this long -> Failsafe, s
  double failsafe_land_after_s = 10.0;  // still lost this long in Failsafe -> land in place, s
  // The state estimate lost: the hold is flown on dead reckoning, which drifts
  // (docs/control.md), so it lands sooner than on a scan loss.
  double failsafe_estimate_land_after_s = 5.0;
  double link_loss_home_after_s = 0.0;  // > 0: ground link lost this long -> homing; <= 0: ignore
                                        // (Mars: the mission is autonomous by design)
};

// What the flight stack knows this step.
struct SupervisorInput {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // estimated position, m
  bool takeoff_height_reached = false;
  bool landed = true;
  bool no_reachable_frontier = false;  // explorer: D and I empty or all inaccessible
  bool reposition_active = false;      // explorer/planner: flying to a frontier of I
  bool trajectory_complete = false;    // a trajectory plan's last point is reached
  double energy_remaining_J = 0.0;
  double energy_to_home_J = 0.0;       // e.g. energyToHome_J(path length home, hover power)
  double power_W = 0.0;                // present electrical power, for the look-ahead
  double energy_capacity_J = 0.0;      // > 0: battery capacity (overrides Config), for the reserve
  bool estimate_ok = true;  // false: position and velocity are dead-reckoned (no fresh fix)
  bool scans_ok = true;
  bool link_ok = true;
};

struct PlanDecision {
  bool accepted = false;
  std::string reason;              // "accepted", "already accepted", or why rejected
  std::vector<PlanIssue> issues;   // validation issues when rejected for content
};

// Everything the supervisor holds, for a checkpoint (onboard/checkpoint.hpp):
// restore() of a state() gives a supervisor that decides as this one would.
// Times are mission-clock stamps (the simulator's, or the vehicle's).
struct SupervisorState {
  MissionPlan plan;
  bool has_plan = false;
  Phase phase = Phase::Idle;
  Phase resume_phase = Phase::Explore;
  Phase failsafe_from = Phase::Explore;
  double mission_start_t_s = 0.0;
  double mission_time_s = 0.0;
  double last_transition_t_s = 0.0;
  std::string last_reason;
  Eigen::Vector3d home_W = Eigen::Vector3d::Zero();
  double unhealthy_since_t_s = -1.0;
  double no_frontier_since_t_s = -1.0;
  double link_lost_since_t_s = -1.0;
  bool aborted_down = false;
  bool landing_at_home = false;
  double capacity_J = 0.0;
};

struct CommandDecision {
  bool accepted = false;
  std::string reason;  // e.g. "start rejected: no plan accepted"
};

struct Transition {
  double t_s = 0.0;
  Phase from = Phase::Idle;
  Phase to = Phase::Idle;
  std::string reason;
};

class MissionSupervisor {
 public:
  using Config = SupervisorConfig;

  explicit MissionSupervisor(const Config& config = {});

  // Validates; the same (id, version) again is accepted without any reset;
  // another plan while airborne is rejected.
  PlanDecision offerPlan(const MissionPlan& plan, double t_s);

  CommandDecision command(CommandKind kind, double t_s);

  void update(const SupervisorInput& in);

  Phase phase() const { return phase_; }
  double missionTime_s() const { return mission_time_s_; }
  const std::string& lastReason() const { return last_reason_; }
  double lastTransitionTime_s() const { return last_transition_t_s_; }
  bool hasPlan() const { return has_plan_; }
  const MissionPlan& plan() const { return plan_; }  // meaningful if hasPlan()
  const Eigen::Vector3d& home_W() const { return home_W_; }
  // Landing because the vehicle reached home (not in place after a command or
  // a failsafe): the descent belongs over home itself, the take-off point when
  // home_at_start, whose column the vehicle has already flown through.
  bool landingAtHome() const { return phase_ == Phase::Landing && landing_at_home_; }
  double reserve_J() const;  // battery_reserve_frac * capacity (input's if given, else Config's)
  const Config& config() const { return config_; }

  // Transitions since the last call (for event logs); rare, so a vector is fine.
  std::vector<Transition> takeTransitions();

  // For a checkpoint: the whole state, and a supervisor put back into one
  // (pending transitions dropped; the next update() is taken as the first
  // input, so a start is refused until a state has been seen again).
  SupervisorState state() const;
  void restore(const SupervisorState& s);

 private:
  void transition(Phase to, double t_s, const std::string& reason);
  bool healthy(const SupervisorInput& in) const { return in.estimate_ok && in.scans_ok; }
  // Rules that end exploration; true if a transition happened.
  bool checkReturnTriggers(const SupervisorInput& in, bool exploring);
  CommandDecision reject(CommandKind kind, const std::string& why) const;
  CommandDecision accept(const std::string& why) const { return {true, why}; }

  Config config_;
  MissionPlan plan_;
  bool has_plan_ = false;
  Phase phase_ = Phase::Idle;
  Phase resume_phase_ = Phase::Explore;    // phase to return to after Paused
  Phase failsafe_from_ = Phase::Explore;   // phase to return to after Failsafe
  double mission_start_t_s_ = 0.0;
  double mission_time_s_ = 0.0;
  double last_transition_t_s_ = 0.0;
  std::string last_reason_ = "waiting for a plan";
  Eigen::Vector3d home_W_ = Eigen::Vector3d::Zero();
  bool has_input_ = false;
  SupervisorInput last_in_;
  double unhealthy_since_t_s_ = -1.0;      // < 0: healthy
  double no_frontier_since_t_s_ = -1.0;
  double link_lost_since_t_s_ = -1.0;
  bool aborted_down_ = false;
  bool landing_at_home_ = false;  // the last transition was Homing -> Landing at home
  double capacity_J_ = 0.0;  // from the input; <= 0: use config_.battery_capacity_J
  std::vector<Transition> transitions_;
};

}  // namespace mcq::mission
