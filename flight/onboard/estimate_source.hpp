#pragma once
// Which state a control step flies on, and what happens when there is none.
//
//   measured   the IMU's attitude and rate, position and velocity from the
//              navigation fixes, carried by inertial dead reckoning between
//              and without fixes (control::InertialNavigator);
//   predicted  no usable IMU sample: attitude and rate from the vehicle
//              model driven by the rotor commands sent, tilt corrected by
//              the fixes' velocity (control::AttitudePredictor), position
//              and velocity from the newest fix;
//   held       no IMU sample and nothing to predict from, for less than
//              state_timeout_s: the last rotor command stays (what the ESCs
//              do anyway);
//   descent    the last resort after that: every rotor a little below hover,
//              open loop, until samples return.
//
// The supervisor sees the first two through VehicleEstimate's flags
// (dead_reckoned, attitude_predicted: its estimate-loss failsafe); the
// changes between them are events (estimate_lost / estimate_restored,
// imu_lost / imu_restored). Time is the samples' and the caller's.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "autonomy/flight_stack.hpp"
#include "control/attitude_predictor.hpp"
#include "control/inertial_navigator.hpp"
#include "control/vehicle_config.hpp"

namespace mcq::onboard {

struct EstimateSourceConfig {
  // Position and velocity from the fixes, dead reckoning on the IMU without
  // them (its gravity is set from the vehicle).
  control::InertialNavigatorConfig navigator;
  control::AttitudePredictorConfig predictor;  // its vehicle is set from the vehicle given
  // After this long without a usable IMU sample (mission time) the IMU is
  // lost (imu_lost), and without a prediction the held command becomes the
  // last-resort descent.
  double state_timeout_s = 0.3;
  // Paced: after this long without a usable IMU sample, while its samples are
  // refused (or none came for state_timeout_s), each new fix drives a step.
  double imu_predict_after_s = 0.02;
  double failsafe_descent_frac = 0.97;  // of the hover rotor speed
};

using Rotors = std::array<double, 8>;
// Reports an event: code, text, warning.
using PostEvent = std::function<void(const std::string&, const std::string&, bool)>;

class EstimateSource {
 public:
  EstimateSource(const EstimateSourceConfig& config, const control::VehicleConfig& vehicle, PostEvent post);

  // Samples the process layer accepted (finite, in time).
  void onImu(const control::ImuReading& imu);
  // An IMU sample refused for its content: a failing sensor behind a live driver.
  void onImuRefused() { imu_failing_ = true; }
  // False: older than the navigator's deadline at the IMU's time (refused).
  bool onFix(const control::NavigationFix& fix);
  // Every rotor command sent, whoever decided it (the predictor is driven by them).
  void onCommand(double t_s, const Rotors& omega);

  // A fix has ever been had: there is something to fly on.
  bool ready() const { return nav_.valid(); }
  bool haveImu() const { return have_imu_; }
  bool haveFix() const { return have_fix_; }
  double lastImu_s() const { return last_imu_.t_s; }

  // The state of a step on the IMU sample just taken (measured).
  const autonomy::VehicleEstimate& measured();
  // A step at t_s without a usable IMU sample: the predicted state when
  // there is one (estimate() then holds it), else nullopt and the command to
  // send (held, or the descent once state_timeout_s is over or there is no
  // state at all; off on the ground).
  std::optional<Rotors> withoutImu(double t_s, bool airborne);
  // Paced: a new fix and no usable IMU sample for imu_predict_after_s: true
  // when the step at the fix's stamp is to be flown on the prediction.
  bool flyOnNewFix();
  // Paced, between samples: the last-resort descent to send now (mission
  // time now_s) when IMU samples stopped for state_timeout_s and fixes too.
  std::optional<Rotors> watch(double now_s);

  const autonomy::VehicleEstimate& estimate() const { return est_; }
  std::uint64_t stepsPredicted() const { return steps_predicted_; }
  std::uint64_t stepsWithoutImu() const { return steps_without_imu_; }
  std::uint64_t ignoredFixes() const { return nav_.ignoredFixes(); }

 private:
  bool predict(double t_s, double since_imu_s);
  Rotors descent(double since_s, bool airborne);

  EstimateSourceConfig config_;
  PostEvent post_;
  double hover_rad_s_;
  control::InertialNavigator nav_;
  control::AttitudePredictor predictor_;
  autonomy::VehicleEstimate est_;
  control::ImuReading last_imu_;  // the newest accepted IMU sample
  control::NavigationFix last_fix_;
  bool have_imu_ = false, have_fix_ = false;
  bool imu_failing_ = false;  // the newest IMU sample was refused for its content
  bool imu_lost_ = false;
  bool estimate_lost_ = false;  // on dead reckoning
  double dead_reckoning_since_t_s_ = 0.0;
  Rotors last_command_{};
  std::uint64_t steps_predicted_ = 0, steps_without_imu_ = 0;
};

}  // namespace mcq::onboard
