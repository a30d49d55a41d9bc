#pragma once
// The flight stack's own record of how it flies, for the status and the
// mission log: the time spent near hover while frontiers remain (the
// paper's hovering statistic), the acceleration at 10 Hz, and the extremes
// of the NMPC input applied between two log rows (thrust, tilt, the tilt
// reference's step per NMPC step: paper Eqs. 5-6). Counts the samples the
// process layer refused. Writes nothing itself (the onboard recorder does).

#include <cstdint>

#include <Eigen/Core>

#include "control/flight_controller.hpp"

namespace mcq::autonomy {

struct FlightStatus;
struct VehicleEstimate;

// The record's mission totals, for a checkpoint (the 10 Hz acceleration
// and the control extremes start afresh).
struct FlightRecordState {
  double explore_time_s = 0.0;
  double near_hover_time_s = 0.0;
  std::uint64_t rejected_samples = 0;
};

class FlightRecord {
 public:
  explicit FlightRecord(double near_hover_speed_m_s) : near_hover_speed_m_s_(near_hover_speed_m_s) {}

  // Every control step; `exploring` = exploring (or re-positioning) with frontiers left.
  void onStep(const VehicleEstimate& est, double dt_s, bool exploring);
  // After a controller update: the NMPC input it applied, once per NMPC solve.
  void onControl(const control::FlightController& controller);
  // The controller was reset: the next input has no predecessor to step from.
  void controllerReset() { has_u_prev_ = false; }
  // Starts a new interval of the control extremes (after a log row).
  void clearControlExtremes() { has_extremes_ = false; }
  void countRejectedSample() { ++rejected_samples_; }
  std::uint64_t rejectedSamples() const { return rejected_samples_; }
  // Its part of the status: accel, near-hover fraction, rejected samples, extremes.
  void fill(FlightStatus& s) const;

  FlightRecordState state() const { return {explore_time_s_, near_hover_time_s_, rejected_samples_}; }
  void restore(const FlightRecordState& s) {
    explore_time_s_ = s.explore_time_s;
    near_hover_time_s_ = s.near_hover_time_s;
    rejected_samples_ = s.rejected_samples;
  }

 private:
  double near_hover_speed_m_s_;
  double explore_time_s_ = 0.0;
  double near_hover_time_s_ = 0.0;
  double accel_t_s_ = -1.0;
  Eigen::Vector3d prev_v_W_ = Eigen::Vector3d::Zero();
  double accel_m_s2_ = 0.0;
  long nmpc_solves_seen_ = 0;
  bool has_u_prev_ = false;
  control::NmpcInput u_prev_ = control::NmpcInput::Zero();
  bool has_extremes_ = false;
  double thrust_min_ = 0.0, thrust_max_ = 0.0, tilt_max_ = 0.0, tilt_step_max_ = 0.0;
  std::uint64_t rejected_samples_ = 0;
};

}  // namespace mcq::autonomy
