#include "autonomy/flight_record.hpp"

#include <algorithm>
#include <cmath>

#include "autonomy/flight_stack.hpp"

namespace mcq::autonomy {

void FlightRecord::onStep(const VehicleEstimate& est, double dt_s, bool exploring) {
  if (exploring && dt_s > 0) {
    explore_time_s_ += dt_s;
    if (est.v_W.norm() < near_hover_speed_m_s_) near_hover_time_s_ += dt_s;
  }
  // Acceleration from the velocity at 10 Hz (per-step differences of a noisy
  // estimate would be noise).
  if (accel_t_s_ < 0) {
    accel_t_s_ = est.t_s;
    prev_v_W_ = est.v_W;
  } else if (est.t_s - accel_t_s_ >= 0.1) {
    accel_m_s2_ = (est.v_W - prev_v_W_).norm() / (est.t_s - accel_t_s_);
    prev_v_W_ = est.v_W;
    accel_t_s_ = est.t_s;
  }
}

void FlightRecord::onControl(const control::FlightController& controller) {
  const long solves = controller.nmpcStatistics().solves;
  if (solves == nmpc_solves_seen_) return;
  nmpc_solves_seen_ = solves;
  // The input the controller applies (u0 after its rate clamp), per NMPC step.
  const control::NmpcInput u = controller.lastNmpcResult().u0;
  const double tilt = std::max(std::abs(u(1)), std::abs(u(2)));
  const double step = has_u_prev_ ? (u.tail<2>() - u_prev_.tail<2>()).cwiseAbs().maxCoeff() : 0.0;
  u_prev_ = u;
  has_u_prev_ = true;
  if (!has_extremes_) {
    thrust_min_ = thrust_max_ = u(0);
    tilt_max_ = tilt;
    tilt_step_max_ = step;
    has_extremes_ = true;
    return;
  }
  thrust_min_ = std::min(thrust_min_, u(0));
  thrust_max_ = std::max(thrust_max_, u(0));
  tilt_max_ = std::max(tilt_max_, tilt);
  tilt_step_max_ = std::max(tilt_step_max_, step);
}

void FlightRecord::fill(FlightStatus& s) const {
  s.accel_m_s2 = accel_m_s2_;
  s.rejected_samples = rejected_samples_;
  s.near_hover_frac = explore_time_s_ > 0 ? near_hover_time_s_ / explore_time_s_ : 0.0;
  if (has_extremes_) {
    s.thrust_min_m_s2 = thrust_min_;
    s.thrust_max_m_s2 = thrust_max_;
    s.tilt_ref_max_rad = tilt_max_;
    s.tilt_ref_step_max_rad = tilt_step_max_;
  }
}

}  // namespace mcq::autonomy
