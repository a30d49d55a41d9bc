#pragma once
// Straight-segment clearance on the octree for the "directly accessible" test of the
// D set (paper Sec. 6, the text beside Alg. 2: Alg. 2 itself tests only alpha and h_r).
#include <Eigen/Core>

#include "explorer/cell_state.hpp"

namespace mcq::explorer {

struct SegmentCheckConfig {
  /// Vehicle radius margin: no occupied cell within this distance of the segment.
  double vehicle_radius_m = 0.6;
  /// Unknown cells along the way are accepted (the vehicle will see them first).
  bool allow_unknown = true;
};

/// True if no occupied cell (and, unless allowed, no unknown cell) lies on the
/// segment from a_W to b_W or on the probe points of a tube of the given radius
/// around it (centre line plus 8 directions at the full and at half the radius,
/// sampled every resolution along the segment).
bool segmentClear(CellStateReader& reader, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                  const SegmentCheckConfig& cfg);

}  // namespace mcq::explorer
