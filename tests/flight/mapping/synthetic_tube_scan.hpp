#pragma once
// Analytic VLP-16-like scan inside a straight circular tube (axis along world x,
// closed by end walls), for the mapping tests and benchmarks. No simulator needed.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace mcq::mapping::testing {

struct TubeScanConfig {
  double tube_radius_m = 5.0;      ///< "5 m tube": radius 5 m
  double tube_half_length_m = 60;  ///< end walls at x = +-half length
  int rings = 16;                  ///< VLP-16: -15..+15 deg every 2 deg
  double elev_min_deg = -15.0;
  double elev_step_deg = 2.0;
  int azimuth_steps = 1800;        ///< 0.2 deg
  double range_noise_m = 0.02;     ///< Gaussian, seeded
  std::uint64_t seed = 7;
};

/// Points (world frame) seen from origin_W inside the tube; every ray hits a wall.
inline std::vector<Eigen::Vector3f> tubeScan(const Eigen::Vector3d& origin_W,
                                             const TubeScanConfig& c = TubeScanConfig{}) {
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> noise(0.0, c.range_noise_m);
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(static_cast<std::size_t>(c.rings * c.azimuth_steps));
  const double kDeg = M_PI / 180.0;
  for (int i = 0; i < c.rings; ++i) {
    const double el = (c.elev_min_deg + c.elev_step_deg * i) * kDeg;
    for (int j = 0; j < c.azimuth_steps; ++j) {
      const double az = 2.0 * M_PI * j / c.azimuth_steps;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      // Cylinder y^2 + z^2 = R^2: solve |o_yz + t d_yz| = R for t > 0.
      const double a = d.y() * d.y() + d.z() * d.z();
      const double b = 2.0 * (origin_W.y() * d.y() + origin_W.z() * d.z());
      const double cc = origin_W.y() * origin_W.y() + origin_W.z() * origin_W.z() -
                        c.tube_radius_m * c.tube_radius_m;
      double t = 1e9;
      if (a > 1e-12) t = (-b + std::sqrt(b * b - 4.0 * a * cc)) / (2.0 * a);
      // End walls.
      if (d.x() > 1e-12) t = std::min(t, (c.tube_half_length_m - origin_W.x()) / d.x());
      if (d.x() < -1e-12) t = std::min(t, (-c.tube_half_length_m - origin_W.x()) / d.x());
      t += noise(rng);
      pts.emplace_back((origin_W + t * d).cast<float>());
    }
  }
  return pts;
}

}  // namespace mcq::mapping::testing
