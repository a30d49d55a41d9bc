#pragma once
// The flight process's DDS layer: takes the simulator's (or the vehicle's)
// clock, IMU samples, navigation estimate, scans and battery, and the ground's plans, commands and map
// requests; runs the FlightStack at every IMU step and the exploration
// pipeline on its worker; publishes rotor commands, status, events and map
// chunks; writes the mission log.

#include <atomic>
#include <memory>
#include <string>

#include "app/clock.hpp"
#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/flight_stack.hpp"
#include "control/attitude_predictor.hpp"
#include "control/inertial_navigator.hpp"

namespace mcq::flight {

struct FlightNodeConfig {
  int domain_id = 0;
  std::string log_dir;                   // mission log, map.bt; empty = none
  double exploration_latency_s = 0.1;    // a scan's result takes effect this much later
  double status_period_s = 0.5;          // MissionStatus at 2 Hz
  double log_period_s = 0.1;             // flight_log.csv at 10 Hz
  double map_save_period_s = 60.0;       // map.bt refreshed every this much simulated time
  // Lockstep: do not answer the first step until the mission is started, so
  // the mission begins at simulated t = 0 in every run (determinism).
  bool hold_until_start = true;
  // Position and velocity from the navigation fixes, carried by dead
  // reckoning on the IMU when they are missing (its gravity is set from the
  // controller's vehicle).
  control::InertialNavigatorConfig navigator;
  // IMU loss: every step without a usable IMU sample is flown on the attitude
  // and rate predicted from the vehicle model (control::AttitudePredictor) and
  // the newest navigation fix; after this long without a sample (mission time)
  // the IMU is declared lost (imu_lost). Without a fresh fix or anything to
  // predict from, the old last resort: the held command, then an open-loop
  // descent at failsafe_descent_frac of the hover rotor speed.
  double state_timeout_s = 0.3;
  // Paced: the control steps follow the IMU samples; after this long without
  // a usable one, while its samples are rejected (or none came for
  // state_timeout_s), each new navigation fix drives a step on the predicted
  // attitude.
  double imu_predict_after_s = 0.02;
  control::AttitudePredictorConfig predictor;  // its vehicle is set from the controller's
  // Paced: a control step later than this after the previous one is reported
  // (event control_late, summary.txt): the machine did not keep up.
  double control_gap_report_s = 0.05;
  double failsafe_descent_frac = 0.97;
};

class FlightNode {
 public:
  // `clock` is the process's one time source (shared with the NMPC's compute
  // cap, which main wires to it).
  FlightNode(const FlightNodeConfig& config, std::shared_ptr<Clock> clock,
             const autonomy::FlightStackConfig& stack,
             const autonomy::ExplorationPipelineConfig& pipeline);
  ~FlightNode();
  int run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcq::flight
