#include "explorer/segment_check.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace mcq::explorer {

bool segmentClear(CellStateReader& reader, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                  const SegmentCheckConfig& cfg) {
  const octomap::OcTree& tree = reader.tree();
  const double res = tree.getResolution();
  const Eigen::Vector3d d = b_W - a_W;
  const double len = d.norm();
  // Probe offsets perpendicular to the segment.
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ(), w = Eigen::Vector3d::UnitY();
  if (len > 1e-9) {
    const Eigen::Vector3d t = d / len;
    const Eigen::Vector3d ref =
        std::abs(t.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    u = t.cross(ref).normalized();
    w = t.cross(u);
  }
  Eigen::Vector3d probes[17];
  int n = 0;
  probes[n++] = Eigen::Vector3d::Zero();
  for (double r : {cfg.vehicle_radius_m, 0.5 * cfg.vehicle_radius_m}) {
    if (r <= 0.0) break;
    for (int k = 0; k < 8; ++k) {
      const double phi = k * M_PI / 4.0;
      probes[n++] = r * (std::cos(phi) * u + std::sin(phi) * w);
    }
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(len / res)));
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector3d c = a_W + d * (static_cast<double>(s) / steps);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = c + probes[i];
      octomap::OcTreeKey k;
      if (!tree.coordToKeyChecked(p.x(), p.y(), p.z(), k)) return false;
      const CellState st = reader.state(k);
      if (st == CellState::Occupied) return false;
      if (st == CellState::Unknown && !cfg.allow_unknown) return false;
    }
  }
  return true;
}

}  // namespace mcq::explorer
