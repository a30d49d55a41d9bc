#include "control/mixer.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace mcq::control {

Mixer::Mixer(MixerConfig config) : config_(config), a_(allocationMatrix(config.vehicle)) {
  // Minimum-norm right pseudo-inverse A+ = A' (A A')^-1 (A has full row rank).
  a_pinv_ = a_.transpose() * (a_ * a_.transpose()).inverse();
  lo_ = config_.vehicle.omega_min_rad_s * config_.vehicle.omega_min_rad_s;
  hi_ = config_.vehicle.omega_max_rad_s * config_.vehicle.omega_max_rad_s;
}

double Mixer::maxScale(const Eigen::Matrix<double, 8, 1>& base,
                       const Eigen::Matrix<double, 8, 1>& dir) const {
  double s = 1.0;
  for (int i = 0; i < 8; ++i) {
    const double full = base(i) + dir(i);
    if (full > hi_ && dir(i) > 0.0) s = std::min(s, (hi_ - base(i)) / dir(i));
    if (full < lo_ && dir(i) < 0.0) s = std::min(s, (lo_ - base(i)) / dir(i));
  }
  return std::max(0.0, s);
}

MixerOutput Mixer::mix(const Wrench& w) const {
  MixerOutput out;
  // Lowest priority last: first clamp thrust to what eight rotors can give alone
  // (only bites when thrust by itself is infeasible), so that s = 0 is always feasible.
  const double kt = config_.vehicle.thrust_coeff_N_s2;
  const double t = std::clamp(w.thrust_N, 8.0 * kt * lo_, 8.0 * kt * hi_);
  out.thrust_clamped = t != w.thrust_N;
  const Eigen::Matrix<double, 8, 1> base = a_pinv_.col(0) * t;
  const Eigen::Matrix<double, 8, 1> rp =
      a_pinv_.col(1) * w.torque_Nm_B(0) + a_pinv_.col(2) * w.torque_Nm_B(1);
  const Eigen::Matrix<double, 8, 1> yaw = a_pinv_.col(3) * w.torque_Nm_B(2);
  // Priority: keep roll/pitch whole if possible (scale yaw), else drop yaw and scale
  // roll/pitch (thrust is kept exactly in both cases).
  out.roll_pitch_scale = maxScale(base, rp);
  Eigen::Matrix<double, 8, 1> o2;
  if (out.roll_pitch_scale < 1.0) {
    out.yaw_scale = 0.0;
    o2 = base + out.roll_pitch_scale * rp;
  } else {
    out.yaw_scale = maxScale(base + rp, yaw);
    o2 = base + rp + out.yaw_scale * yaw;
  }
  o2 = o2.cwiseMax(lo_).cwiseMin(hi_);  // numerical safety only
  for (int i = 0; i < 8; ++i) out.omega_rad_s[static_cast<size_t>(i)] = std::sqrt(o2(i));
  out.achieved = a_ * o2;
  return out;
}

}  // namespace mcq::control
