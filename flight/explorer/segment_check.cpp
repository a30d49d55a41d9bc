#include "explorer/segment_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace mcq::explorer {

namespace {
// OcTree::coordToKeyChecked for one axis with the same arithmetic (floor of
// resolution_factor * coordinate, resolution_factor = 1 / resolution), without
// the call to floor() that was half of the classification's instructions.
bool axisKey(double resolution_factor, double coord, octomap::key_type& key) {
  const double v = resolution_factor * coord;
  if (!(v > -1e9 && v < 1e9)) return false;  // far off the key range (or NaN)
  int i = static_cast<int>(v);
  if (v < i) --i;  // floor
  const int scaled = i + 32768;
  if (scaled < 0 || scaled >= 65536) return false;
  key = static_cast<octomap::key_type>(scaled);
  return true;
}
}  // namespace

bool segmentClear(CellStateReader& reader, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                  const SegmentCheckConfig& cfg) {
  const octomap::OcTree& tree = reader.tree();
  const double res = tree.getResolution();
  const double rf = 1.0 / res;  // as OcTreeBaseImpl::setResolution computes it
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
  // The answer is the same in any order of the samples: walk each probe line
  // along the segment (its samples stay in one cached block for several
  // steps) starting with the centre line, and read a cell met twice in a row
  // once. The sample points are those of the plain definition.
  const Eigen::Vector3d step = d / steps;  // sample spacing, <= one cell
  const double edge_m = CellStateReader::kBlockEdge * res;
  constexpr double kMargin_m = 1e-6;  // >> rounding of the sample points, << a cell
  for (int i = 0; i < n; ++i) {
    octomap::OcTreeKey prev;
    bool have_prev = false;
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector3d c = a_W + d * (static_cast<double>(s) / steps);
      const Eigen::Vector3d p = c + probes[i];
      octomap::OcTreeKey k;
      if (!axisKey(rf, p.x(), k[0]) || !axisKey(rf, p.y(), k[1]) || !axisKey(rf, p.z(), k[2])) return false;
      if (have_prev && k == prev) continue;
      prev = k;
      have_prev = true;
      const CellState st = reader.state(k);
      if (st == CellState::Occupied) return false;
      if (st == CellState::Unknown && !cfg.allow_unknown) return false;
      if (!reader.blockClear(k, cfg.allow_unknown)) continue;
      // A block with nothing that could fail the probe: skip the samples that
      // stay inside it by more than kMargin_m (they would all pass).
      double skip = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        const double lo = (static_cast<double>(k[a] & ~(CellStateReader::kBlockEdge - 1u)) - 32768.0) * res;
        if (step[a] > 0.0) skip = std::min(skip, (lo + edge_m - kMargin_m - p[a]) / step[a]);
        if (step[a] < 0.0) skip = std::min(skip, (lo + kMargin_m - p[a]) / step[a]);
      }
      if (skip >= 1.0) s += static_cast<int>(std::min(skip, static_cast<double>(steps)));
    }
  }
  return true;
}

}  // namespace mcq::explorer
