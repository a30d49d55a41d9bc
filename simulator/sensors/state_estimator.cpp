#include "sensors/state_estimator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mcq::sensors {
namespace {
void checkStd(double v, const char* field) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("StateEstimator::Config.") + field + " must be finite and >= 0");
}
}  // namespace

StateEstimator::StateEstimator(const Config& config) : config_(config), rng_(config.seed) {
  checkStd(config.pos_std_m, "pos_std_m");
  checkStd(config.vel_std_m_s, "vel_std_m_s");
  checkStd(config.att_std_rad, "att_std_rad");
  checkStd(config.rate_std_rad_s, "rate_std_rad_s");
}

Eigen::Vector3d StateEstimator::draw(double std_dev) {
  // Always draw, so the sequence of one field does not depend on the others.
  const Eigen::Vector3d n(normal_(rng_), normal_(rng_), normal_(rng_));
  return std_dev * n;
}

Estimate StateEstimator::estimate(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W,
                                  const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& w_B) {
  Estimate e;
  e.p_W = p_W + draw(config_.pos_std_m);
  e.v_W = v_W + draw(config_.vel_std_m_s);
  // Attitude error as a small body-frame rotation: q_est = q * exp(delta).
  const Eigen::Vector3d d = draw(config_.att_std_rad);
  const double angle = d.norm();
  const Eigen::Quaterniond dq =
      angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, d / angle)) : Eigen::Quaterniond::Identity();
  e.q_WB = (q_WB.normalized() * dq).normalized();
  e.w_B = w_B + draw(config_.rate_std_rad_s);
  return e;
}

}  // namespace mcq::sensors
