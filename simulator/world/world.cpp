#include "world/world.hpp"

#include <cmath>

#include "world/embree_scene.hpp"
#include "world/mesh_io.hpp"

namespace mcq::world {

struct World::Impl {
  std::string name;
  std::uint64_t seed{0};
  Eigen::Vector3d start_pos_W{Eigen::Vector3d::Zero()};
  double start_yaw_rad{0.0};
  std::optional<CaveModel> model;  // YAML worlds only
  TriangleMesh mesh;
  std::unique_ptr<EmbreeScene> scene;  // after mesh: it points at it
  Eigen::AlignedBox3d bounds;
};

World World::fromYaml(const std::string& path, const MeshConfig& config) {
  return fromSpec(loadWorldYaml(path), config);
}

World World::fromSpec(const WorldSpec& spec, const MeshConfig& config) {
  validateWorldSpec(spec);
  auto impl = std::make_shared<Impl>();
  impl->name = spec.name;
  impl->seed = spec.seed;
  impl->start_pos_W = spec.start_pos_W;
  impl->start_yaw_rad = spec.start_yaw_rad;
  impl->model.emplace(spec, config.cave);
  impl->mesh = buildWorldMesh(*impl->model, config);
  impl->scene = std::make_unique<EmbreeScene>(impl->mesh);
  impl->bounds = impl->model->bounds();
  impl->bounds.extend(impl->mesh.bounds());
  return World(std::move(impl));
}

World World::fromMesh(const std::string& mesh_path, const Eigen::Vector3d& start_pos_W, double start_yaw_rad) {
  return fromTriangles(loadMesh(mesh_path), start_pos_W, start_yaw_rad, mesh_path);
}

World World::fromTriangles(TriangleMesh mesh, const Eigen::Vector3d& start_pos_W, double start_yaw_rad,
                           const std::string& name) {
  if (!start_pos_W.allFinite() || !std::isfinite(start_yaw_rad)) throw WorldError(name + ": start pose must be finite");
  auto impl = std::make_shared<Impl>();
  impl->name = name;
  impl->start_pos_W = start_pos_W;
  impl->start_yaw_rad = start_yaw_rad;
  impl->mesh = std::move(mesh);
  impl->scene = std::make_unique<EmbreeScene>(impl->mesh);
  impl->bounds = impl->mesh.bounds();
  return World(std::move(impl));
}

const TriangleMesh& World::mesh() const { return impl_->mesh; }

bool World::isFree(const Eigen::Vector3d& p_W) const {
  if (impl_->model) return impl_->model->isFree(p_W);
  if (!impl_->bounds.contains(p_W)) return false;
  // Ray parity, majority of three skewed directions (a ray that grazes an edge
  // or leaves through an opening can miscount; two rarely both do).
  static const Eigen::Vector3f dirs[3] = {Eigen::Vector3f(1.0f, 0.0123f, 0.0371f).normalized(),
                                          Eigen::Vector3f(-0.0217f, 1.0f, 0.0139f).normalized(),
                                          Eigen::Vector3f(0.0311f, -0.0173f, 1.0f).normalized()};
  const Eigen::Vector3f p = p_W.cast<float>();
  int inside = 0;
  for (const auto& d : dirs) inside += impl_->scene->crossings(p, d) % 2;
  return inside >= 2;
}

std::optional<Eigen::Vector3d> World::closestSurfacePoint(const Eigen::Vector3d& p_W, double max_m) const {
  const auto c = impl_->scene->closestPoint(p_W.cast<float>(), static_cast<float>(max_m));
  if (!c.second) return std::nullopt;
  return c.second->cast<double>();
}

double World::distanceToSurface(const Eigen::Vector3d& p_W, double max_m) const {
  return impl_->scene->closestDistance(p_W.cast<float>(), static_cast<float>(max_m));
}

bool World::collides(const Eigen::Vector3d& p_W, double radius_m) const {
  return !isFree(p_W) || distanceToSurface(p_W, radius_m + 1.0) < radius_m;
}

std::optional<double> World::floorHeightBelow(const Eigen::Vector3d& p_W) const {
  const auto t = impl_->scene->firstHit(p_W.cast<float>(), Eigen::Vector3f(0, 0, -1), 0.0f,
                                        std::numeric_limits<float>::infinity());
  if (!t) return std::nullopt;
  return p_W.z() - static_cast<double>(*t);
}

std::optional<double> World::castRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                     double max_range_m) const {
  const auto t = impl_->scene->firstHit(origin_W.cast<float>(), dir_W.normalized().cast<float>(), 0.0f,
                                        static_cast<float>(max_range_m));
  if (!t) return std::nullopt;
  return static_cast<double>(*t);
}

const Eigen::Vector3d& World::startPosition() const { return impl_->start_pos_W; }
double World::startYaw() const { return impl_->start_yaw_rad; }
const std::string& World::name() const { return impl_->name; }
std::uint64_t World::seed() const { return impl_->seed; }
const Eigen::AlignedBox3d& World::bounds() const { return impl_->bounds; }
const CaveModel* World::caveModel() const { return impl_->model ? &*impl_->model : nullptr; }

}  // namespace mcq::world
