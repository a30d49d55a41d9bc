#pragma once
// The onboard flight stack as one plain C++ object: mission supervisor,
// path following, reactive avoidance (APF), NMPC control chain, failsafes and
// mission statistics. The flight process (flight/app) feeds it samples and
// time, runs the ExplorationPipeline on a worker thread when it asks for it,
// and sends the rotor speeds step() returns. Nothing here reads a clock.

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "autonomy/execution_gate.hpp"
#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/path_follower.hpp"
#include "autonomy/trajectory.hpp"
#include "control/flight_controller.hpp"
#include "control/potential_field.hpp"
#include "mission/energy.hpp"
#include "mission/supervisor.hpp"

namespace mcq::autonomy {

struct FlightStackConfig {
  control::FlightControllerConfig controller = control::makeFlightControllerConfig({});
  control::PotentialFieldConfig apf;
  PathFollowerConfig follower;
  mission::SupervisorConfig supervisor;
  mission::ReturnEnergyConfig energy;  // energy to home: model, power and speed averaging
  // The return speed is measured only while at least this much path is left
  // (the carrot's look-ahead plus the arrival radius: cruising, not arriving), m.
  double energy_speed_min_remaining_m = 3.0;
  double scan_timeout_s = 0.6;       // no scan this long: scans lost
  double takeoff_tolerance_m = 0.3;  // take-off height reached within this
  double landing_descent_m = 0.5;    // landing reference this far below the vehicle
  // Landing at home: first over home itself, within this horizontal distance
  // (homing ends within the supervisor's home_radius_m, 0.75 m, and the floor
  // beside the take-off point may be anything: in the demo world the vehicle
  // starts on a boulder whose edge is 0.65 m away), then down. If it cannot
  // get there within the timeout it descends where it is, as before.
  double landing_align_m = 0.15;
  double landing_align_timeout_s = 15.0;
  double landed_speed_m_s = 0.08;    // below this while descending ...
  double landed_confirm_s = 1.0;     // ... for this long: landed
  // On dead reckoning the velocity has the drift's error (0.08 m/s after 11 s
  // in the state-loss-lands case, docs/control.md), but the touchdown itself is
  // in it exactly (the accelerometer feels it): landed when the vertical speed
  // stays below half the ~0.5 m/s landing descent. The same check on a
  // predicted attitude (IMU lost): the fixes' vertical speed is all it needs.
  double landed_vertical_speed_dead_reckoned_m_s = 0.25;
  double near_hover_speed_m_s = 0.15;  // "near hover" for the plan-while-flying statistic
  double apf_crop_m = 4.0;           // scan points kept for the APF (around the sensor)
  // A hold's F_r at its equilibrium p* = hold + F_r(p*), recomputed on each
  // scan, not at the vehicle (false: at the vehicle, as before session 6;
  // docs/control.md "Loop gain").
  bool apf_hold_at_equilibrium = true;
  // rho relative to the lidar (the paper's rho), not to the body origin 0.15 m
  // below it. Off: with it the default mission took 785 s and 15 re-positions
  // instead of 747 s and 6 (docs/control.md "Loop gain").
  bool apf_from_sensor = false;
  double explore_speed_floor_m_s = 0.2;  // direction of travel needs this much speed
  double reposition_same_goal_m = 4.0;   // a re-position to within this of the last one is the same
};

struct VehicleEstimate {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  // Position and velocity carried by inertial dead reckoning: no fresh
  // navigation fix (control::InertialNavigator). The supervisor's failsafe.
  bool dead_reckoned = false;
  // Attitude and body rate predicted from the vehicle model, not measured: the
  // IMU is lost (control::AttitudePredictor). Also the supervisor's failsafe,
  // and the landed check is the vertical speed's, as on dead reckoning.
  bool attitude_predicted = false;
};

struct BatteryReading {
  double t_s = 0.0;
  double soc = 1.0;
  double energy_used_J = 0.0;
  double capacity_J = 0.0;
  double power_W = 0.0;
};

// What the status topic and the mission log carry.
struct FlightStatus {
  double t_s = 0.0;
  mission::Phase phase = mission::Phase::Idle;
  double mission_time_s = 0.0;
  double time_budget_s = 0.0;
  std::string plan_id;
  std::uint32_t plan_version = 0;
  VehicleEstimate estimate;
  double yaw_rad = 0.0;
  double forward_speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
  double yaw_rate_rad_s = 0.0;
  BatteryReading battery;
  double energy_to_home_J = 0.0;
  double explored_volume_m3 = 0.0;
  double distance_from_base_m = 0.0;
  bool goal_valid = false;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  GoalKind goal_kind = GoalKind::None;
  std::size_t frontiers_direct = 0;
  std::size_t frontiers_indirect = 0;
  std::uint64_t repositions = 0;
  std::uint64_t rejected_samples = 0;
  double near_hover_frac = 0.0;
  std::string reason;
  // Control record (docs/control.md): the position reference handed to the
  // controller, the trajectory time (-1 outside a trajectory plan's flight),
  // and the extremes of the applied NMPC input u0 = [T, phi_ref, theta_ref]
  // since the last clearControlExtremes(): thrust and tilt bounds, and the
  // per-NMPC-step change of phi_ref/theta_ref (paper Eq. 5).
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();
  double trajectory_time_s = -1.0;
  double thrust_min_m_s2 = 0.0, thrust_max_m_s2 = 0.0;
  double tilt_ref_max_rad = 0.0;
  double tilt_ref_step_max_rad = 0.0;
};

class FlightStack {
 public:
  explicit FlightStack(const FlightStackConfig& config = {});

  // From the ground.
  mission::PlanDecision offerPlan(const mission::MissionPlan& plan, double t_s);
  mission::CommandDecision command(mission::CommandKind kind, double t_s);

  // Sensor inputs (already validated by the process layer).
  void onBattery(const BatteryReading& battery);
  // A scan in the world frame; keeps the points near the sensor for the APF.
  void onScan(double t_s, const std::vector<Eigen::Vector3f>& points_W, const Eigen::Vector3d& origin_W);
  // The process layer counts samples it refused.
  void countRejectedSample() { ++rejected_samples_; }
  std::uint64_t rejectedSamples() const { return rejected_samples_; }
  // A valid scan arrived (for the scans-lost failsafe), whether or not it is mapped.
  void noteScan(double t_s) { last_scan_t_s_ = std::max(last_scan_t_s_, t_s); }

  // What the next exploration job should do (mode, home), and its result.
  void fillExplorationRequest(ExplorationInput& in);
  void applyExploration(const ExplorationOutput& out);

  // The 200 Hz step: rotor speeds for the vehicle state at est.t_s.
  std::array<double, 8> step(const VehicleEstimate& est);

  FlightStatus status() const;
  mission::Phase phase() const { return supervisor_.phase(); }
  const mission::MissionSupervisor& supervisor() const { return supervisor_; }
  std::vector<mission::Transition> takeTransitions() { return supervisor_.takeTransitions(); }
  const control::FlightController& controller() const { return controller_; }
  // How exploration results are flown (the plan's exploration.execution).
  const ExecutionGate& executionGate() const { return gate_; }
  // True once a mission has been flown and the vehicle is down again.
  bool missionEnded() const;
  // Starts a new interval of the control extremes in status() (after a log row).
  void clearControlExtremes();

 private:
  Eigen::Vector3d referenceFor(const VehicleEstimate& est, double dt_s, double& yaw_ref, Eigen::Vector3d& v_ref);
  Eigen::Vector3d holdReference(const VehicleEstimate& est, double dt_s);
  void updateStatistics(const VehicleEstimate& est, double dt_s);
  void recordControl();
  bool flyingTrajectory() const;
  bool detectLanded(const VehicleEstimate& est);
  // A valid scan came within scan_timeout_s before t_s.
  bool scansFresh(double t_s) const {
    return last_scan_t_s_ >= 0 && t_s - last_scan_t_s_ < config_.scan_timeout_s;
  }

  FlightStackConfig config_;
  mission::MissionSupervisor supervisor_;
  control::FlightController controller_;
  control::PotentialField apf_;
  PathFollower follower_;
  ExecutionGate gate_;

  bool has_estimate_ = false;
  VehicleEstimate last_est_;
  double last_scan_t_s_ = -1.0;
  BatteryReading battery_;
  std::vector<Eigen::Vector3f> apf_points_W_;   // near the sensor, world frame
  std::vector<Eigen::Vector3f> apf_rel_;        // scratch: relative to the vehicle (or the hold)
  std::uint64_t apf_scan_seq_ = 0;              // counts changes of apf_points_W_
  Eigen::Vector3d apf_sensor_W_ = Eigen::Vector3d::Zero();  // lidar origin - body origin, at the scan
  // The hold's APF equilibrium, for apf_points_W_ at apf_hold_seq_ and hold_W_ = apf_hold_for_W_.
  control::HoldEquilibrium apf_hold_;
  std::uint64_t apf_hold_seq_ = 0;
  Eigen::Vector3d apf_hold_for_W_ = Eigen::Vector3d::Zero();

  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero();
  double start_yaw_ = 0.0;
  bool started_ = false;       // a mission has begun (left Idle)
  bool airborne_seen_ = false;
  Eigen::Vector3d hold_W_ = Eigen::Vector3d::Zero();
  bool holding_ = false;
  double yaw_hold_ = 0.0;
  double slow_since_t_s_ = -1.0;
  bool landed_ = true;
  bool landing_align_ = false;       // landing at home: still moving over home
  double landing_align_since_t_s_ = 0.0;

  ExplorationOutput last_exploration_;
  bool has_exploration_ = false;
  std::uint64_t repositions_ = 0;
  GoalKind following_ = GoalKind::None;
  bool has_reposition_goal_ = false;
  Eigen::Vector3d last_reposition_goal_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_fwd_W_ = Eigen::Vector3d::UnitX();
  mission::ReturnEnergyEstimator return_energy_;  // measured cruise power and speed
  mission::Phase prev_phase_ = mission::Phase::Idle;
  double accel_t_s_ = -1.0;
  double last_energy_to_home_J_ = 0.0;

  // trajectory plan
  double trajectory_tau_s_ = -1.0;   // s since take-off height reached; -1 before
  std::vector<double> trajectory_yaw_rad_;  // each point's heading (resolveTrajectoryYaw)
  Eigen::Vector3d p_ref_W_ = Eigen::Vector3d::Zero();

  // control record
  long nmpc_solves_seen_ = 0;
  bool has_u_prev_ = false;
  control::NmpcInput u_prev_ = control::NmpcInput::Zero();
  bool has_extremes_ = false;
  double thrust_min_ = 0.0, thrust_max_ = 0.0, tilt_max_ = 0.0, tilt_step_max_ = 0.0;

  // statistics
  std::uint64_t rejected_samples_ = 0;
  double explore_time_s_ = 0.0;
  double near_hover_time_s_ = 0.0;
  Eigen::Vector3d prev_v_W_ = Eigen::Vector3d::Zero();
  double accel_m_s2_ = 0.0;
  double prev_step_t_s_ = -1.0;
};

}  // namespace mcq::autonomy
