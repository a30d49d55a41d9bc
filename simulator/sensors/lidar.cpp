#include "sensors/lidar.hpp"

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>
#include <random>
#include <stdexcept>
#include <string>

#include "world/embree_scene.hpp"

namespace mcq::sensors {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("LidarConfig.") + field + " " + what);
}

constexpr int kPacket = 16;  // rtcIntersect16

// Standard normal draws by Box-Muller, two per 64-bit draw of the seeded
// engine: about 3x cheaper than std::normal_distribution here and fully
// specified (the same numbers with every standard library).
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  float operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const std::uint64_t bits = rng_();
    // Two uniforms in (0, 1]: 32 bits each, never exactly 0 (log would blow up).
    const float u1 = (static_cast<float>(bits >> 40) + 1.0f) * (1.0f / 16777216.0f);
    const float u2 = static_cast<float>((bits >> 8) & 0xFFFFFFu) * (1.0f / 16777216.0f);
    const float r = std::sqrt(-2.0f * std::log(u1));
    const float a = 6.28318530718f * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 rng_;
  float spare_{0.0f};
  bool has_spare_{false};
};

}  // namespace

Eigen::Isometry3d lidarPose(const Eigen::Isometry3d& T_W_B, const Eigen::Vector3d& p_B_L) {
  Eigen::Isometry3d T_B_L = Eigen::Isometry3d::Identity();
  T_B_L.translation() = p_B_L;  // mounted level: no rotation
  return T_W_B * T_B_L;
}

struct Lidar::Impl {
  LidarConfig config;
  int n_az{0};
  // Ray directions in L, index a * rings + r (the public order).
  std::vector<Eigen::Vector3f> dir_L;
  // Cast order: packets of 16 neighbouring azimuths of one ring (the most
  // coherent packets, ~2.5x faster than single rays); entries index dir_L.
  std::vector<int> cast_order;
  std::vector<std::uint16_t> ring_of;
  std::vector<float> t_of;
  std::unique_ptr<world::EmbreeScene> scene;
  // The scan is cast in `threads` contiguous parts of cast_order, part k by
  // worker k (part 0 by the caller), each with its own noise stream, so the
  // result does not depend on thread scheduling.
  std::vector<Gaussian> normals;
  std::vector<std::pair<int, int>> parts;         // [begin, end) of cast_order
  std::vector<std::vector<LidarPoint>> part_out;  // scratch per part (k >= 1)
  std::vector<std::thread> workers;
  std::mutex mu;
  std::condition_variable cv;
  std::uint64_t generation{0};
  int pending{0};
  bool quit{false};
  Eigen::Matrix3f scan_R_WL{Eigen::Matrix3f::Identity()};  // pose of the scan being cast
  Eigen::Vector3f scan_o_W{Eigen::Vector3f::Zero()};

  void castPart(int part, std::vector<LidarPoint>& out);
  void workerLoop(int part);
  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(mu);
      quit = true;
    }
    cv.notify_all();
    for (auto& t : workers) t.join();
  }
};

Lidar::Lidar(const LidarConfig& c, const world::TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  require(c.rings >= 1 && c.rings <= 65535, "rings", "must be in 1..65535");
  require(c.fov_v_deg >= 0.0 && c.fov_v_deg < 180.0, "fov_v_deg", "must be in [0, 180)");
  require(c.az_step_deg > 0.0 && c.az_step_deg <= 360.0, "az_step_deg", "must be in (0, 360]");
  require(c.rate_hz > 0.0 && std::isfinite(c.rate_hz), "rate_hz", "must be > 0");
  require(c.min_range_m >= 0.0, "min_range_m", "must be >= 0");
  require(c.max_range_m > c.min_range_m && std::isfinite(c.max_range_m), "max_range_m", "must be > min_range_m");
  require(c.range_noise_std_m >= 0.0 && std::isfinite(c.range_noise_std_m), "range_noise_std_m", "must be >= 0");
  Impl& m = *impl_;
  m.config = c;
  m.n_az = static_cast<int>(std::lround(360.0 / c.az_step_deg));
  require(c.threads >= 1 && c.threads <= 16, "threads", "must be in 1..16");
  const std::size_t n = static_cast<std::size_t>(m.n_az) * static_cast<std::size_t>(c.rings);
  m.dir_L.reserve(n);
  for (int a = 0; a < m.n_az; ++a)
    for (int r = 0; r < c.rings; ++r) {
      const double el = c.rings == 1 ? 0.0 : (-0.5 * c.fov_v_deg + c.fov_v_deg * r / (c.rings - 1)) * M_PI / 180.0;
      const double az = 2.0 * M_PI * a / m.n_az;
      m.dir_L.emplace_back(static_cast<float>(std::cos(el) * std::cos(az)),
                           static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)));
      m.ring_of.push_back(static_cast<std::uint16_t>(r));
      m.t_of.push_back(static_cast<float>(a / (m.n_az * c.rate_hz)));
    }
  for (int a0 = 0; a0 < m.n_az; a0 += kPacket)
    for (int r = 0; r < c.rings; ++r)
      for (int a = a0; a < std::min(a0 + kPacket, m.n_az); ++a) m.cast_order.push_back(a * c.rings + r);
  m.scene = std::make_unique<world::EmbreeScene>(mesh);  // Embree copies the mesh data
  const int n_cast = static_cast<int>(m.cast_order.size());
  for (int k = 0; k < c.threads; ++k) {
    // Part 0 keeps the seed itself (one thread = the single-stream scan).
    m.normals.emplace_back(c.seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(k));
    m.parts.emplace_back(n_cast * k / c.threads, n_cast * (k + 1) / c.threads);
  }
  m.part_out.resize(static_cast<std::size_t>(c.threads));
  for (int k = 1; k < c.threads; ++k) m.workers.emplace_back([&m, k] { m.workerLoop(k); });
}

void Lidar::Impl::workerLoop(int part) {
  std::uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mu);
  while (true) {
    cv.wait(lock, [&] { return quit || generation != seen; });
    if (quit) return;
    seen = generation;
    lock.unlock();
    castPart(part, part_out[static_cast<std::size_t>(part)]);
    lock.lock();
    if (--pending == 0) cv.notify_all();
  }
}

Lidar::~Lidar() = default;
Lidar::Lidar(Lidar&&) noexcept = default;
Lidar& Lidar::operator=(Lidar&&) noexcept = default;

const LidarConfig& Lidar::config() const { return impl_->config; }
int Lidar::azimuths() const { return impl_->n_az; }
int Lidar::rayCount() const { return static_cast<int>(impl_->dir_L.size()); }
Eigen::Vector3f Lidar::rayDirection(int ring, int azimuth) const {
  return impl_->dir_L[static_cast<std::size_t>(azimuth) * static_cast<std::size_t>(impl_->config.rings) +
                      static_cast<std::size_t>(ring)];
}

void Lidar::scan(const Eigen::Isometry3d& T_W_L, std::vector<LidarPoint>& out) {
  Impl& m = *impl_;
  out.clear();
  out.reserve(m.dir_L.size());
  m.scan_R_WL = T_W_L.rotation().cast<float>();
  m.scan_o_W = T_W_L.translation().cast<float>();
  if (!m.workers.empty()) {
    std::lock_guard<std::mutex> lock(m.mu);
    m.pending = static_cast<int>(m.workers.size());
    ++m.generation;
  }
  m.cv.notify_all();
  m.castPart(0, out);
  if (!m.workers.empty()) {
    std::unique_lock<std::mutex> lock(m.mu);
    m.cv.wait(lock, [&] { return m.pending == 0; });
    for (std::size_t k = 1; k < m.part_out.size(); ++k)
      out.insert(out.end(), m.part_out[k].begin(), m.part_out[k].end());
  }
}

void Lidar::Impl::castPart(int part, std::vector<LidarPoint>& out) {
  Impl& self = *this;  // (the caller's Impl in scan())
  if (part != 0) out.clear();
  Gaussian& normal = self.normals[static_cast<std::size_t>(part)];
  const Eigen::Matrix3f R_WL = self.scan_R_WL;
  const Eigen::Vector3f o_W = self.scan_o_W;
  const float t_near = static_cast<float>(self.config.min_range_m);
  const float t_far = static_cast<float>(self.config.max_range_m);
  const float noise_std = static_cast<float>(self.config.range_noise_std_m);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRayHit16 rh;
  int valid[kPacket];
  const int n = self.parts[static_cast<std::size_t>(part)].second;
  int packet_ray[kPacket];
  int count = 0;
  for (int base = self.parts[static_cast<std::size_t>(part)].first; base < n; base += count) {
    // A packet never spans two rings (nor two parts): it ends where the azimuth block does.
    count = 0;
    const int ring = self.ring_of[static_cast<std::size_t>(self.cast_order[static_cast<std::size_t>(base)])];
    while (count < kPacket && base + count < n &&
           self.ring_of[static_cast<std::size_t>(self.cast_order[static_cast<std::size_t>(base + count)])] == ring) {
      packet_ray[count] = self.cast_order[static_cast<std::size_t>(base + count)];
      ++count;
    }
    for (int k = 0; k < kPacket; ++k) {
      valid[k] = k < count ? -1 : 0;
      const Eigen::Vector3f d = k < count ? (R_WL * self.dir_L[static_cast<std::size_t>(packet_ray[k])]).eval()
                                          : Eigen::Vector3f::UnitX();
      rh.ray.org_x[k] = o_W.x();
      rh.ray.org_y[k] = o_W.y();
      rh.ray.org_z[k] = o_W.z();
      rh.ray.dir_x[k] = d.x();
      rh.ray.dir_y[k] = d.y();
      rh.ray.dir_z[k] = d.z();
      rh.ray.tnear[k] = t_near;
      rh.ray.tfar[k] = t_far;
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = 0xFFFFFFFFu;  // ray masks are compiled in: 0 would hit nothing
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, self.scene->handle(), &ctx, &rh);
    for (int k = 0; k < count; ++k) {
      if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
      const std::size_t i = static_cast<std::size_t>(packet_ray[k]);
      const float range = rh.ray.tfar[k] + (noise_std > 0.0f ? noise_std * normal() : 0.0f);
      const Eigen::Vector3f p = range * self.dir_L[i];
      out.push_back(LidarPoint{p.x(), p.y(), p.z(), self.ring_of[i], self.t_of[i]});
    }
  }
}

}  // namespace mcq::sensors
