#pragma once
// The direction of travel V_fwd of Alg. 2 (paper Eq. 2,
// V_fwd = (P_k+1 - P_k).normalize()), taken in the horizontal plane: the
// paper's theta is a 2D horizontal field of view and h_r bounds the height
// difference on its own. With the 3D displacement a climb made "ahead" mean
// "up": at the end of the take-off climb the first goal was the highest
// cluster within h_r in any direction, and a vehicle climbing in a shaft kept
// choosing the clusters above it (long tube: back to the skylight, up its
// shaft and out of its open top).
#include <cmath>

#include <Eigen/Core>

namespace mcq::autonomy {

/// displacement_W: position change since the last scan; yaw_rad: heading;
/// min_displacement_m: a horizontal displacement up to this is "not moving
/// sideways" (hover, take-off, a vertical climb): the heading is used then.
inline Eigen::Vector3d directionOfTravel(const Eigen::Vector3d& displacement_W, double yaw_rad,
                                         double min_displacement_m) {
  const Eigen::Vector3d d(displacement_W.x(), displacement_W.y(), 0.0);
  if (d.norm() > min_displacement_m) return d.normalized();
  return Eigen::Vector3d(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
}

}  // namespace mcq::autonomy
