#include "gbplanner/edge_check.hpp"

#include <algorithm>
#include <cmath>

namespace mcq::gbplanner {

bool segmentAdmissible(MapView& map, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) {
  const double len = (b_W - a_W).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * map.resolution()))));
  // The ends first (most refusals are there), then the inside.
  if (!map.fits(a_W) || !map.fits(b_W)) return false;
  for (int i = 1; i < n; ++i)
    if (!map.fits(a_W + (b_W - a_W) * (static_cast<double>(i) / n))) return false;
  return true;
}

}  // namespace mcq::gbplanner
