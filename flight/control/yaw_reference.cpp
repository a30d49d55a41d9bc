#include "control/yaw_reference.hpp"

#include <algorithm>
#include <cmath>

namespace mcq::control {

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

YawReference::YawReference(YawReferenceConfig config) : config_(config) {}

void YawReference::reset(double yaw_rad) { sp_ = YawSetpoint{wrapAngle(yaw_rad), 0.0}; }

YawSetpoint YawReference::update(double target_yaw_rad, double dt_s) {
  if (!(dt_s > 0.0)) return sp_;
  const double err = wrapAngle(target_yaw_rad - sp_.yaw_rad);
  // Largest rate from which the discrete (dt_s-step) deceleration at max_accel stops at
  // the target: v = a dt (sqrt(1/4 + 2|e|/(a dt^2)) - 1/2); no overshoot, no reversal.
  const double adt = config_.max_accel_rad_s2 * dt_s;
  const double stop_rate =
      adt * (std::sqrt(0.25 + 2.0 * std::abs(err) / (adt * dt_s)) - 0.5);
  double want = std::copysign(std::min({config_.max_rate_rad_s, stop_rate,
                                        std::abs(err) / dt_s}), err);
  const double dr = config_.max_accel_rad_s2 * dt_s;
  sp_.yaw_rate_rad_s = std::clamp(want, sp_.yaw_rate_rad_s - dr, sp_.yaw_rate_rad_s + dr);
  sp_.yaw_rad = wrapAngle(sp_.yaw_rad + sp_.yaw_rate_rad_s * dt_s);
  return sp_;
}

}  // namespace mcq::control
