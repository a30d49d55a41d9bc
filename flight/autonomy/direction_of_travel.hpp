#pragma once
// The direction of travel V_fwd of Alg. 2 (paper Eq. 2,
// V_fwd = (P_k+1 - P_k).normalize(), the direction of motion), from the
// estimated velocity, in the horizontal plane.
// - Velocity, not the difference of two position estimates 0.1 s apart: at
//   0.9 m/s a scan period is 9 cm of travel, and the estimate's position noise
//   swung that difference by +-30 deg from scan to scan (straight tube, the
//   velocity estimate within +-4 deg): beyond theta/2 = 45 deg the clusters
//   straight ahead left D, and a "dead end" in mid-tube sent the vehicle back
//   (re-positions and dithering; seed 4 of the straight tube: 4 re-positions).
// - Horizontal: the paper's theta is a 2D horizontal field of view and h_r
//   bounds the height difference on its own. With the 3D direction a climb
//   made "ahead" mean "up": at the end of the take-off climb the first goal was
//   the highest cluster within h_r in any direction, and a vehicle climbing in a
//   shaft kept choosing the clusters above it (long tube: back to the
//   skylight, up its shaft and out of its open top).
#include <cmath>

#include <Eigen/Core>

namespace mcq::autonomy {

/// v_W: estimated velocity; yaw_rad: heading; min_speed_m_s: a horizontal
/// speed up to this is "not moving sideways" (hover, take-off, a vertical
/// climb): the heading is used then.
inline Eigen::Vector3d directionOfTravel(const Eigen::Vector3d& v_W, double yaw_rad, double min_speed_m_s) {
  const Eigen::Vector3d v(v_W.x(), v_W.y(), 0.0);
  if (v.norm() > min_speed_m_s) return v.normalized();
  return Eigen::Vector3d(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
}

}  // namespace mcq::autonomy
