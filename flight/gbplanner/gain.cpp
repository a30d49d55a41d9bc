#include "gbplanner/gain.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace mcq::gbplanner {

void GainConfig::validate() const {
  if (!(range_m > 0.0)) throw std::invalid_argument("gain.range_m must be > 0");
  if (!(v_half_fov_rad >= 0.0 && v_half_fov_rad < M_PI / 2)) throw std::invalid_argument("gain.v_half_fov_rad must be in [0, pi/2)");
  if (!(h_fov_rad > 0.0 && h_fov_rad <= 2 * M_PI + 1e-9)) throw std::invalid_argument("gain.h_fov_rad must be in (0, 2 pi]");
  if (!(ray_step_rad > 0.0)) throw std::invalid_argument("gain.ray_step_rad must be > 0");
  if (!(frontier_fraction >= 0.0 && frontier_fraction <= 1.0)) throw std::invalid_argument("gain.frontier_fraction must be in [0, 1]");
}

namespace {
struct CellHash {
  std::size_t operator()(const CellIndex3& c) const {
    return static_cast<std::size_t>((c.x * 73856093) ^ (c.y * 19349663) ^ (c.z * 83492791));
  }
};
}  // namespace

VolumetricGain volumetricGain(MapView& map, const Eigen::Vector3d& p_W, const GainConfig& cfg, double heading_rad) {
  VolumetricGain g;
  const double res = map.resolution();
  const double step = res;  // a cell a step (a ray may cut a corner cell: walls are several cells thick)
  const int n_steps = static_cast<int>(std::ceil(cfg.range_m / step));
  const bool full_circle = cfg.h_fov_rad >= 2 * M_PI - 1e-9;
  const int n_h = std::max(1, static_cast<int>(std::round(cfg.h_fov_rad / cfg.ray_step_rad)) + (full_circle ? 0 : 1));
  const int n_v = std::max(1, static_cast<int>(std::floor(2 * cfg.v_half_fov_rad / cfg.ray_step_rad + 1e-9)) + 1);
  std::unordered_set<CellIndex3, CellHash> seen;
  const CellIndex3 own = cellIndexOf(p_W, res);
  seen.insert(own);
  for (int iv = 0; iv < n_v; ++iv) {
    const double el = n_v == 1 ? 0.0 : -cfg.v_half_fov_rad + 2 * cfg.v_half_fov_rad * iv / (n_v - 1);
    for (int ih = 0; ih < n_h; ++ih) {
      const double az = full_circle ? 2 * M_PI * ih / n_h
                                    : heading_rad - 0.5 * cfg.h_fov_rad + cfg.h_fov_rad * ih / std::max(1, n_h - 1);
      const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      CellIndex3 prev = own;
      for (int k = 1; k <= n_steps; ++k) {
        const Eigen::Vector3d q = p_W + dir * (step * k);
        const CellIndex3 c = cellIndexOf(q, res);
        if (c == prev) continue;
        prev = c;
        const Occupancy s = map.state(q);
        const bool fresh = seen.insert(c).second;
        if (s == Occupancy::Occupied) {
          if (fresh) ++g.occupied;
          break;  // the ray ends at the wall
        }
        if (!fresh) continue;
        if (s == Occupancy::Unknown) ++g.unknown;
        else ++g.free;
      }
    }
  }
  const std::size_t total = g.unknown + g.free + g.occupied;
  g.gain_m3 = static_cast<double>(g.unknown) * res * res * res;
  g.frontier = total > 0 && g.unknown > 0 &&
               static_cast<double>(g.unknown) >= cfg.frontier_fraction * static_cast<double>(total);
  return g;
}

}  // namespace mcq::gbplanner
