#include "control/potential_field.hpp"

#include <algorithm>
#include <cmath>

namespace mcq::control {

namespace {
Eigen::Vector3d saturate(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm && n > 0.0 ? Eigen::Vector3d(v * (max_norm / n)) : v;
}
}  // namespace

PotentialField::PotentialField(PotentialFieldConfig config) : config_(config) {}

void PotentialField::reset() {
  force_prev_.setZero();
  has_prev_ = false;
}

Eigen::Vector3d PotentialField::repulsiveForce(const std::vector<Eigen::Vector3f>& pts,
                                               int* used) const {
  // A linear scan: a 10 Hz scan of ~10^4 points costs ~10 us here, cheaper than a kd-tree build.
  const double rf = config_.influence_radius_m;
  const float rf2 = static_cast<float>(rf * rf);
  const float rmin2 = static_cast<float>(config_.min_point_range_m * config_.min_point_range_m);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int count = 0;
  for (const Eigen::Vector3f& rho : pts) {
    const float r2 = rho.squaredNorm();
    if (r2 > rf2 || r2 < rmin2 || !std::isfinite(r2)) continue;
    const double r = std::sqrt(static_cast<double>(r2));
    const double k = 1.0 - r / rf;
    f -= config_.repulsive_gain * k * k * rho.cast<double>() / r;
    ++count;
  }
  if (used != nullptr) *used = count;
  return f;
}

PotentialFieldOutput PotentialField::update(const Eigen::Vector3d& p_W,
                                            const Eigen::Vector3d& waypoint_W,
                                            const std::vector<Eigen::Vector3f>& pts,
                                            double dt_s) {
  PotentialFieldOutput out;
  out.repulsive_W = saturate(repulsiveForce(pts, &out.points_used), config_.max_repulsive_m);
  // F_a = w_1 - p (paper), saturated.
  const Eigen::Vector3d to_wp = waypoint_W - p_W;
  out.attractive_W = saturate(to_wp, config_.max_attractive_m);
  Eigen::Vector3d f = out.attractive_W + out.repulsive_W;
  // Rate-of-change saturation (stable, non-oscillatory references).
  if (has_prev_ && dt_s > 0.0) {
    f = force_prev_ + saturate(f - force_prev_, config_.max_rate_m_s * dt_s);
  }
  force_prev_ = f;
  has_prev_ = true;
  // Normalisation to a constant step length step_m whenever |F| >= step_m (the usual
  // case: F_a alone saturates at max_attractive_m > step_m). A smaller F is kept as is:
  // scaling it up too would make the reference chatter by +-step_m around the point
  // where attraction and repulsion balance (seen in closed loop in front of a wall).
  const double n = f.norm();
  out.force_W = n > config_.step_m ? Eigen::Vector3d(f * (config_.step_m / n)) : f;
  out.p_ref_W = p_W + out.force_W;  // p_ref = F + p (paper)
  return out;
}

}  // namespace mcq::control
