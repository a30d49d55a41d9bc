#pragma once
// The vehicle may fly the straight segment a -> b: it fits (MapView::fits:
// known free, the planner's clearance) at every point sampled along it at
// most half a map cell apart, both ends included.
#include <Eigen/Core>

#include "gbplanner/map_view.hpp"

namespace mcq::gbplanner {

bool segmentAdmissible(MapView& map, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W);

}  // namespace mcq::gbplanner
