#pragma once
// PCL voxel-grid downsampling behind a PCL-free interface.
#include <vector>

#include <Eigen/Core>

namespace mcq::mapping {

/// Replaces each occupied voxel of size leaf_m by the centroid of its points.
void voxelFilter(const std::vector<Eigen::Vector3f>& in, float leaf_m,
                 std::vector<Eigen::Vector3f>& out);

}  // namespace mcq::mapping
