#pragma once
// A spinning multi-ring lidar (VLP-16-like) ray-cast against a world mesh with
// Embree 3. Points are in the lidar frame L (FLU, origin at the sensor).
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "world/triangle_mesh.hpp"

namespace mcq::sensors {

struct LidarConfig {
  int rings{16};
  double fov_v_deg{30.0};          // rings spread evenly over +-fov_v/2
  double az_step_deg{0.2};         // 1800 azimuths a revolution
  double rate_hz{10.0};            // revolutions a second (sets t_offset_s)
  double max_range_m{100.0};
  double min_range_m{0.5};
  double range_noise_std_m{0.02};  // Gaussian, along the ray
  std::uint64_t seed{1};
  // Threads casting one scan (the caller's plus threads-1 persistent
  // workers); each part of the scan has its own noise stream, so a scan is
  // the same for a seed whatever the scheduling.
  int threads{2};
};

struct LidarPoint {
  float x, y, z;            // lidar frame L, metres
  std::uint16_t ring;       // 0 = lowest elevation
  float t_offset_s;         // time of this azimuth after the scan start
};

// The pose used to cast a scan; the lidar mount on the vehicle (p_B) is the
// caller's business: T_W_L = T_W_B * T_B_L.
Eigen::Isometry3d lidarPose(const Eigen::Isometry3d& T_W_B, const Eigen::Vector3d& p_B_L = {0.0, 0.0, 0.15});

class Lidar {
 public:
  // Builds an Embree scene of its own from the mesh (copied). Throws
  // std::invalid_argument naming the field for a bad config.
  Lidar(const LidarConfig& config, const world::TriangleMesh& mesh);
  ~Lidar();
  Lidar(Lidar&&) noexcept;
  Lidar& operator=(Lidar&&) noexcept;

  // One revolution from a single pose (no motion distortion: the whole scan is
  // cast from T_W_L; t_offset_s tells when each azimuth would have been
  // measured). Misses (no hit in [min_range, max_range]) are omitted. 'out' is
  // cleared and refilled; reuse it to avoid allocation. Successive scans draw
  // fresh noise from the seeded generator (deterministic sequence).
  void scan(const Eigen::Isometry3d& T_W_L, std::vector<LidarPoint>& out);

  const LidarConfig& config() const;
  int azimuths() const;   // rays per ring
  int rayCount() const;   // rings * azimuths
  // Unit ray direction in L of ring r, azimuth index a (azimuth 0 = +x, CCW).
  Eigen::Vector3f rayDirection(int ring, int azimuth) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcq::sensors
