#pragma once
// What the flight stack's parts share: its configuration, the state it flies
// on, the battery it reads and the status it reports (the status topic and
// the mission log carry it).

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/path_follower.hpp"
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
  // scan, not at the vehicle (false: at the vehicle, the earlier form;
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
  // per-NMPC-step change of phi_ref/theta_ref (paper Eqs. 5-6).
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();
  double trajectory_time_s = -1.0;
  double thrust_min_m_s2 = 0.0, thrust_max_m_s2 = 0.0;
  double tilt_ref_max_rad = 0.0;
  double tilt_ref_step_max_rad = 0.0;
};

}  // namespace mcq::autonomy
