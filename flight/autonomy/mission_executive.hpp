#pragma once
// The mission executive: what the vehicle is doing and where it should be.
// Runs the mission supervisor on the state, the battery, the scans and the
// exploration results; keeps the take-off point, the holds, the landing over
// home, the trajectory clock and the path being followed; prices the way
// home (measured cruise power and speed); and at every control step says
// what the reference generator is to fly (a ReferenceRequest). Owns no
// controller and no avoidance: FlightStack wires the three.

#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "autonomy/execution_gate.hpp"
#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/flight_types.hpp"
#include "autonomy/path_follower.hpp"
#include "autonomy/reference_generator.hpp"
#include "mission/energy.hpp"
#include "mission/supervisor.hpp"

namespace mcq::autonomy {

// Everything the executive needs to go on with a mission, for a checkpoint
// (onboard/checkpoint.hpp). The path being followed is not kept: a restored
// executive holds where the vehicle is until the next exploration result
// plans again from there. Of the last exploration result only what the
// status and the supervisor read is kept (no path).
struct ExecutiveState {
  mission::SupervisorState supervisor;
  mission::ReturnEnergyState return_energy;
  BatteryReading battery;
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();
  double start_yaw = 0.0;
  bool started = false;
  bool airborne_seen = false;
  Eigen::Vector3d hold_W = Eigen::Vector3d::Zero();
  bool holding = false;
  double yaw_hold = 0.0;
  bool landed = true;
  bool landing_align = false;
  double landing_align_since_t_s = 0.0;
  std::uint64_t repositions = 0;
  GoalKind following = GoalKind::None;
  bool has_reposition_goal = false;
  Eigen::Vector3d last_reposition_goal_W = Eigen::Vector3d::Zero();
  double last_energy_to_home_J = 0.0;
  double trajectory_tau_s = -1.0;
  std::vector<double> trajectory_yaw_rad;
  // The last exploration result, without its path.
  bool has_exploration = false;
  GoalKind exploration_kind = GoalKind::None;
  Eigen::Vector3d exploration_goal_W = Eigen::Vector3d::Zero();
  bool no_reachable_frontier = false;
  std::uint64_t frontiers_direct = 0, frontiers_indirect = 0;
  double explored_volume_m3 = 0.0;
  double home_path_length_m = -1.0;
};

class MissionExecutive {
 public:
  explicit MissionExecutive(const FlightStackConfig& config);

  mission::PlanDecision offerPlan(const mission::MissionPlan& plan, double t_s);
  mission::CommandDecision command(mission::CommandKind kind, double t_s) { return supervisor_.command(kind, t_s); }
  void onBattery(const BatteryReading& battery) { battery_ = battery; }
  // A valid scan at t_s (the scans-lost failsafe), mapped or not.
  void noteScan(double t_s) { last_scan_t_s_ = std::max(last_scan_t_s_, t_s); }
  void scanIn(double t_s) { last_scan_t_s_ = t_s; }
  bool scansFresh(double t_s) const {
    return last_scan_t_s_ >= 0 && t_s - last_scan_t_s_ < config_.scan_timeout_s;
  }

  void fillExplorationRequest(ExplorationInput& in);
  void applyExploration(const ExplorationOutput& out);

  // What the step decided besides the phase.
  struct Decision {
    bool took_off = false;    // the take-off began: the control chain starts afresh
    bool rotors_off = false;  // on the ground (or touched down): no control
  };
  Decision update(const VehicleEstimate& est, double dt_s);
  // After update(), unless the rotors are off.
  ReferenceRequest request(const VehicleEstimate& est);

  // Exploring (or re-positioning) with frontiers left: the hovering statistic counts.
  bool exploringWithFrontiers() const;
  bool missionEnded() const;
  mission::Phase phase() const { return supervisor_.phase(); }
  const mission::MissionSupervisor& supervisor() const { return supervisor_; }
  std::vector<mission::Transition> takeTransitions() { return supervisor_.takeTransitions(); }
  const ExecutionGate& executionGate() const { return gate_; }
  bool hasEstimate() const { return has_estimate_; }
  const VehicleEstimate& lastEstimate() const { return last_est_; }
  // Its part of the status.
  void fill(FlightStatus& s) const;

  // For a checkpoint. restore() needs the plan in the state (it is the
  // accepted plan again: gate and return speed as offerPlan sets them); the
  // phase goes on without a transition, so an airborne vehicle is never sent
  // through a take-off again. Until the next exploration result with a path
  // it holds where the first state after the restore finds it (in a hold or
  // a descent: at the restored hold point).
  ExecutiveState state() const;
  void restore(const ExecutiveState& s);

 private:
  bool flyingTrajectory() const;
  bool detectLanded(const VehicleEstimate& est);
  void updateReturnEnergy(const VehicleEstimate& est);

  FlightStackConfig config_;
  mission::MissionSupervisor supervisor_;
  PathFollower follower_;
  ExecutionGate gate_;
  mission::ReturnEnergyEstimator return_energy_;  // measured cruise power and speed

  bool has_estimate_ = false;
  VehicleEstimate last_est_;
  double last_scan_t_s_ = -1.0;
  BatteryReading battery_;

  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero();
  double start_yaw_ = 0.0;
  bool started_ = false;  // a mission has begun (left Idle)
  bool airborne_seen_ = false;
  Eigen::Vector3d hold_W_ = Eigen::Vector3d::Zero();
  bool holding_ = false;
  double yaw_hold_ = 0.0;
  double slow_since_t_s_ = -1.0;
  bool landed_ = true;
  bool landing_align_ = false;  // landing at home: still moving over home
  double landing_align_since_t_s_ = 0.0;

  ExplorationOutput last_exploration_;
  bool has_exploration_ = false;
  std::uint64_t repositions_ = 0;
  GoalKind following_ = GoalKind::None;
  bool has_reposition_goal_ = false;
  Eigen::Vector3d last_reposition_goal_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_fwd_W_ = Eigen::Vector3d::UnitX();
  mission::Phase prev_phase_ = mission::Phase::Idle;
  double last_energy_to_home_J_ = 0.0;

  bool resume_hold_ = false;  // restored: hold at the next state's position

  // trajectory plan
  double trajectory_tau_s_ = -1.0;          // s since take-off height reached; -1 before
  std::vector<double> trajectory_yaw_rad_;  // each point's heading (resolveTrajectoryYaw)
};

}  // namespace mcq::autonomy
