#pragma once
// A lidar sweep as the onboard layer takes it: points in the lidar frame,
// the lidar's mount on the body, the sensor's range. It is placed in the
// world with the state of the control step that starts its exploration job.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "autonomy/flight_stack.hpp"

namespace mcq::onboard {

struct LidarPoint {
  float x = 0.f, y = 0.f, z = 0.f;
  std::uint16_t ring = 0;  // 0 = lowest beam
};

struct LidarScanSample {
  double t_s = 0.0;
  std::vector<LidarPoint> points_L;
  Eigen::Vector3d p_B_L = Eigen::Vector3d::Zero();  // lidar origin in the body frame (finite)
  float max_range_m = 100.f;                        // finite, > 0
};

// The scan in the world frame with the estimate `est`. Non-finite or
// out-of-range points are dropped (counted in `dropped`).
inline void scanToWorld(const LidarScanSample& s, const autonomy::VehicleEstimate& est,
                        std::vector<Eigen::Vector3f>& points_W, Eigen::Vector3d& origin_W, std::size_t& dropped) {
  const Eigen::Matrix3f R = est.q_WB.toRotationMatrix().cast<float>();
  origin_W = est.p_W + est.q_WB * s.p_B_L;
  const Eigen::Vector3f o = origin_W.cast<float>();
  const float max_r = s.max_range_m * 1.05f;
  points_W.clear();
  points_W.reserve(s.points_L.size());
  dropped = 0;
  for (const auto& pt : s.points_L) {
    const Eigen::Vector3f pl(pt.x, pt.y, pt.z);
    if (!pl.allFinite() || pl.norm() > max_r || pt.ring >= 128) {
      ++dropped;
      continue;
    }
    points_W.push_back(R * pl + o);
  }
}

}  // namespace mcq::onboard
