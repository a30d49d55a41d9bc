#pragma once
// Internal: an Embree 3 scene of one TriangleMesh. This header includes Embree;
// include it only from .cpp files (the world and sensors libraries), never from
// a public header.
#include <optional>
#include <utility>

#include <embree3/rtcore.h>

#include "world/triangle_mesh.hpp"

namespace mcq::world {

// The process-wide Embree device (created once; a device owns a thread pool
// and starting threads is slow, so all scenes share it).
RTCDevice sharedEmbreeDevice();

class EmbreeScene {
 public:
  explicit EmbreeScene(const TriangleMesh& mesh);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene handle() const { return scene_; }

  // Euclidean distance from p to the closest triangle, or max_radius_m if none
  // is closer.
  double closestDistance(const Eigen::Vector3f& p, float max_radius_m) const;
  // The same, with the closest surface point (none if nothing is that close).
  std::pair<double, std::optional<Eigen::Vector3f>> closestPoint(const Eigen::Vector3f& p, float max_radius_m) const;
  // First hit distance along a unit direction in (t_near, t_far), if any.
  std::optional<float> firstHit(const Eigen::Vector3f& org, const Eigen::Vector3f& dir, float t_near,
                                float t_far) const;
  // Number of surface crossings along the ray from org to infinity.
  int crossings(const Eigen::Vector3f& org, const Eigen::Vector3f& dir) const;

 private:
  RTCScene scene_{nullptr};
  const TriangleMesh* mesh_;  // must outlive the scene (used by the point query)
};

}  // namespace mcq::world
