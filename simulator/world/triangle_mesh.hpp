#pragma once
// A plain indexed triangle mesh in the world frame (metres). Float vertices:
// what Embree consumes directly.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mcq::world {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices

  Eigen::AlignedBox3d bounds() const {
    Eigen::AlignedBox3d b;
    b.setEmpty();
    for (const auto& v : vertices) b.extend(v.cast<double>());
    return b;
  }
};

}  // namespace mcq::world
