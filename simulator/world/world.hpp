#pragma once
// The simulated cave: its surface mesh and the queries the simulator needs
// (free space, clearance for collision checking, floor height). Built from a
// world YAML file (analytic free space) or from a mesh file (free space by ray
// parity). Cheap to copy (shared, immutable state).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "world/cave_model.hpp"
#include "world/triangle_mesh.hpp"
#include "world/world_mesh.hpp"
#include "world/world_spec.hpp"

namespace mcq::world {

class World {
 public:
  static World fromYaml(const std::string& path, const MeshConfig& config = {});
  static World fromSpec(const WorldSpec& spec, const MeshConfig& config = {});
  // A mesh world (OBJ/STL/PLY). Its free space is "inside the closed surface"
  // by ray parity, so the mesh should be closed around the air.
  static World fromMesh(const std::string& mesh_path, const Eigen::Vector3d& start_pos_W, double start_yaw_rad);
  static World fromTriangles(TriangleMesh mesh, const Eigen::Vector3d& start_pos_W, double start_yaw_rad,
                             const std::string& name = "mesh");

  const TriangleMesh& mesh() const;
  // Inside the cave air.
  bool isFree(const Eigen::Vector3d& p_W) const;
  // Euclidean distance to the nearest surface triangle (unsigned), capped at
  // max_m. A vehicle sphere of radius r at p collides when
  // !isFree(p) || distanceToSurface(p) < r (see collides()).
  double distanceToSurface(const Eigen::Vector3d& p_W, double max_m = 50.0) const;
  bool collides(const Eigen::Vector3d& p_W, double radius_m) const;
  // The closest surface point within max_m, if any (what distanceToSurface measures to).
  std::optional<Eigen::Vector3d> closestSurfacePoint(const Eigen::Vector3d& p_W, double max_m) const;
  // z of the first surface straight below p, if any.
  std::optional<double> floorHeightBelow(const Eigen::Vector3d& p_W) const;
  // First surface hit along a unit direction within max_range_m (metres).
  std::optional<double> castRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                double max_range_m) const;

  const Eigen::Vector3d& startPosition() const;
  double startYaw() const;
  const std::string& name() const;
  std::uint64_t seed() const;
  const Eigen::AlignedBox3d& bounds() const;
  // The analytic model of a YAML world; nullptr for a mesh world.
  const CaveModel* caveModel() const;

 private:
  struct Impl;
  explicit World(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace mcq::world
