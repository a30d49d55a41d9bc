#include "world/embree_scene.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "world/world_error.hpp"

namespace mcq::world {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3f closestOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                  const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct QueryData {
  const TriangleMesh* mesh;
  float best_sq;
  Eigen::Vector3f best{Eigen::Vector3f::Zero()};
};

bool pointQueryCallback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<QueryData*>(args->userPtr);
  const Eigen::Vector3i& t = data->mesh->triangles[args->primID];
  const Eigen::Vector3f p(args->query->x, args->query->y, args->query->z);
  const Eigen::Vector3f q = closestOnTriangle(p, data->mesh->vertices[static_cast<std::size_t>(t[0])],
                                              data->mesh->vertices[static_cast<std::size_t>(t[1])],
                                              data->mesh->vertices[static_cast<std::size_t>(t[2])]);
  const float d_sq = (q - p).squaredNorm();
  if (d_sq < data->best_sq) {
    data->best_sq = d_sq;
    data->best = q;
    args->query->radius = std::sqrt(d_sq);  // shrink the search (Embree leaves it to us)
    return true;
  }
  return false;
}

}  // namespace

RTCDevice sharedEmbreeDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (d == nullptr) throw WorldError("Embree: cannot create device");
    return d;
  }();
  return device;
}

EmbreeScene::EmbreeScene(const TriangleMesh& mesh) : mesh_(&mesh) {
  if (mesh.triangles.empty()) throw WorldError("Embree scene: mesh has no triangles");
  RTCDevice device = sharedEmbreeDevice();
  scene_ = rtcNewScene(device);
  // ROBUST: rays along shared edges must not slip through the surface.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Copies, not shared buffers: Embree reads 16 bytes past the last vertex.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) std::memcpy(v + 3 * i, mesh.vertices[i].data(), 3 * sizeof(float));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), mesh.triangles.size()));
  const int nv = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const int id = mesh.triangles[i][k];
      if (id < 0 || id >= nv) {
        rtcReleaseGeometry(geom);
        rtcReleaseScene(scene_);
        throw WorldError("mesh triangle " + std::to_string(i) + " has vertex index out of range");
      }
      idx[3 * i + static_cast<std::size_t>(k)] = static_cast<unsigned>(id);
    }
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene_);
}

EmbreeScene::~EmbreeScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
}

double EmbreeScene::closestDistance(const Eigen::Vector3f& p, float max_radius_m) const {
  return closestPoint(p, max_radius_m).first;
}

std::pair<double, std::optional<Eigen::Vector3f>> EmbreeScene::closestPoint(const Eigen::Vector3f& p,
                                                                            float max_radius_m) const {
  RTCPointQuery q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  q.time = 0.0f;
  q.radius = max_radius_m;
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  QueryData data{mesh_, max_radius_m * max_radius_m};
  const bool found = rtcPointQuery(scene_, &q, &ctx, &pointQueryCallback, &data);
  const double d = std::sqrt(static_cast<double>(data.best_sq));
  if (!found) return {d, std::nullopt};
  return {d, data.best};
}

std::optional<float> EmbreeScene::firstHit(const Eigen::Vector3f& org, const Eigen::Vector3f& dir, float t_near,
                                           float t_far) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = org.x();
  rh.ray.org_y = org.y();
  rh.ray.org_z = org.z();
  rh.ray.dir_x = dir.x();
  rh.ray.dir_y = dir.y();
  rh.ray.dir_z = dir.z();
  rh.ray.tnear = t_near;
  rh.ray.tfar = t_far;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;  // Debian's Embree has ray masks on: 0 hits nothing
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return rh.ray.tfar;
}

int EmbreeScene::crossings(const Eigen::Vector3f& org, const Eigen::Vector3f& dir) const {
  int n = 0;
  float t = 0.0f;
  const float inf = std::numeric_limits<float>::infinity();
  // March from hit to hit; a small step past each hit avoids re-hitting it.
  for (int guard = 0; guard < 100000; ++guard) {
    const auto hit = firstHit(org, dir, t, inf);
    if (!hit) break;
    ++n;
    t = *hit + std::max(1e-4f, 1e-6f * *hit);
  }
  return n;
}

}  // namespace mcq::world
