#include "sensors/imu.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mcq::sensors {
namespace {
void checkStd(double v, const char* field) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("ImuConfig.") + field + " must be finite and >= 0");
}
}  // namespace

Imu::Imu(const ImuConfig& config) : config_(config), rng_(config.seed) {
  checkStd(config.accel_bias_std_m_s2, "accel_bias_std_m_s2");
  checkStd(config.accel_std_m_s2, "accel_std_m_s2");
  const Eigen::Vector3d n(normal_(rng_), normal_(rng_), normal_(rng_));
  bias_ = config_.accel_bias_std_m_s2 * n;
}

Eigen::Vector3d Imu::specificForce(const Eigen::Vector3d& a_W, const Eigen::Quaterniond& q_WB,
                                   double gravity_m_s2) {
  const Eigen::Vector3d g_W(0.0, 0.0, -gravity_m_s2);
  // Always draw, so the noise sequence does not depend on the configured std.
  const Eigen::Vector3d n(normal_(rng_), normal_(rng_), normal_(rng_));
  return q_WB.normalized().conjugate() * (a_W - g_W) + bias_ + config_.accel_std_m_s2 * n;
}

}  // namespace mcq::sensors
