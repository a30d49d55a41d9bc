// Lidar against a known smooth cylinder: analytic ranges, rings, timing,
// misses, determinism.
#include <cmath>

#include <gtest/gtest.h>

#include "sensors/lidar.hpp"
#include "world/world.hpp"

using namespace mcq;

namespace {

constexpr double kR = 3.0;   // tube radius
constexpr double kL = 80.0;  // tube length along +x from the skylight at the origin

const world::World& cylinder() {
  static const world::World w = [] {
    world::WorldSpec s;
    s.name = "cylinder";
    s.nodes = {{"sky", {0, 0, 0}}, {"end", {kL, 0, 0}}};
    s.tubes = {{"sky", "end", kR, kR}};
    s.skylight = "sky";
    s.start_pos_W = {40, 0, 0};
    return world::World::fromSpec(s);
  }();
  return w;
}

// Range along d_W from o_W to the infinite cylinder y^2 + z^2 = R^2 (o inside).
double cylinderRange(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double a = d.y() * d.y() + d.z() * d.z();
  const double b = 2.0 * (o.y() * d.y() + o.z() * d.z());
  const double c = o.y() * o.y() + o.z() * o.z() - kR * kR;
  return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
}

Eigen::Isometry3d pose(const Eigen::Vector3d& p, double yaw, double pitch = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

// Checks every point whose ray hits the cylinder body (not the end domes).
void checkAgainstCylinder(const sensors::Lidar& lidar, const std::vector<sensors::LidarPoint>& pts,
                          const Eigen::Isometry3d& T_W_L, double noise_tol_m, double* mean_err, double* rms_err) {
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  const double step = lidar.config().fov_v_deg / (lidar.config().rings - 1);
  for (const auto& p : pts) {
    const Eigen::Vector3d p_L(p.x, p.y, p.z);
    const double range = p_L.norm();
    const Eigen::Vector3d d_L = p_L / range;
    // Ring from elevation: -15 + 2 * ring degrees.
    const double el_deg = std::asin(d_L.z()) * 180.0 / M_PI;
    ASSERT_NEAR(el_deg, -0.5 * lidar.config().fov_v_deg + step * p.ring, 1e-3);
    ASSERT_GE(p.t_offset_s, 0.0f);
    ASSERT_LT(p.t_offset_s, 1.0 / lidar.config().rate_hz);
    const Eigen::Vector3d o = T_W_L.translation(), d = T_W_L.linear() * d_L;
    const double expected = cylinderRange(o, d);
    const Eigen::Vector3d hit = o + expected * d;
    if (hit.x() < 1.0 || hit.x() > kL - 1.0) continue;  // end caps
    // The wall is a polygon (chord error <= 5 mm radially); along a slanted ray
    // that error grows as 1 / cos(incidence). Statistics use near-normal rays.
    const double cos_inc = std::abs(Eigen::Vector3d(0, hit.y(), hit.z()).normalized().dot(d));
    if (cos_inc < 0.2) continue;
    const double err = range - expected;
    ASSERT_LT(std::abs(err), noise_tol_m + 0.0055 / cos_inc)
        << "ring " << p.ring << " range " << range << " expected " << expected;
    if (cos_inc < 0.9) continue;
    sum += err;
    sum_sq += err * err;
    ++n;
  }
  ASSERT_GT(n, 1000);
  *mean_err = sum / n;
  *rms_err = std::sqrt(sum_sq / n);
}

}  // namespace

TEST(Lidar, DefaultConfigIsVlp16Like) {
  sensors::Lidar lidar({}, cylinder().mesh());
  EXPECT_EQ(lidar.azimuths(), 1800);
  EXPECT_EQ(lidar.rayCount(), 28800);
  EXPECT_NEAR(lidar.rayDirection(0, 0).z(), -std::sin(15.0 * M_PI / 180.0), 1e-6);
  EXPECT_NEAR(lidar.rayDirection(15, 450).y(), std::cos(15.0 * M_PI / 180.0), 1e-6);  // az 90 deg = +y
}

TEST(Lidar, NoiselessRangesMatchCylinder) {
  sensors::LidarConfig c;
  c.range_noise_std_m = 0.0;
  sensors::Lidar lidar(c, cylinder().mesh());
  std::vector<sensors::LidarPoint> pts;
  for (const auto& T : {pose({40, 0, 0}, 0.0), pose({30, 1.0, -0.5}, 0.7), pose({50, -0.5, 1.2}, -2.0, 0.3)}) {
    lidar.scan(T, pts);
    EXPECT_EQ(static_cast<int>(pts.size()), lidar.rayCount());  // closed tube: every ray hits
    double mean = 0, rms = 0;
    checkAgainstCylinder(lidar, pts, T, 0.001, &mean, &rms);
    EXPECT_LT(rms, 0.006);
  }
}

TEST(Lidar, NoisyRangesHaveTheConfiguredSpread) {
  sensors::LidarConfig c;
  c.range_noise_std_m = 0.02;
  c.seed = 11;
  sensors::Lidar lidar(c, cylinder().mesh());
  std::vector<sensors::LidarPoint> pts;
  const auto T = pose({40, 0.3, 0.2}, 0.4);
  lidar.scan(T, pts);
  double mean = 0, rms = 0;
  checkAgainstCylinder(lidar, pts, T, 0.02 * 6, &mean, &rms);
  EXPECT_NEAR(mean, -0.003, 0.003);  // chords sit inside the circle: a few mm short on average
  EXPECT_NEAR(rms, 0.02, 0.002);
}

TEST(Lidar, MissesAreOmitted) {
  sensors::LidarConfig c;
  c.max_range_m = 2.5;  // shorter than the 3 m radius
  sensors::Lidar short_lidar(c, cylinder().mesh());
  std::vector<sensors::LidarPoint> pts;
  short_lidar.scan(pose({40, 0, 0}, 0.0), pts);
  EXPECT_TRUE(pts.empty());
  // Under the skylight, tilted to look up the shaft: the rays near the
  // vertical escape to the sky.
  sensors::Lidar lidar({}, cylinder().mesh());
  lidar.scan(pose({0, 0, 0}, 0.0, -M_PI / 2), pts);
  // Rays within atan(2.1 / 15) of the vertical leave through the 2.1 m shaft
  // (15 m high above the lidar); count them from the ray table.
  const double escape_rad = std::atan(0.7 * kR / cylinder().caveModel()->shaft().z_top_m);
  int escaping = 0;
  for (int r = 0; r < lidar.config().rings; ++r)
    for (int a = 0; a < lidar.azimuths(); ++a)
      escaping += lidar.rayDirection(r, a).x() > std::cos(escape_rad);  // L's +x is up here
  EXPECT_GT(escaping, 300);
  EXPECT_NEAR(static_cast<double>(lidar.rayCount() - static_cast<int>(pts.size())), escaping, 0.03 * escaping);
  for (const auto& p : pts) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    EXPECT_GE(r, c.min_range_m - 0.1);
    EXPECT_LE(r, 100.1);
  }
}

TEST(Lidar, DeterministicForASeed) {
  sensors::LidarConfig c;
  c.seed = 5;
  sensors::Lidar a(c, cylinder().mesh()), b(c, cylinder().mesh());
  c.seed = 6;
  sensors::Lidar other(c, cylinder().mesh());
  std::vector<sensors::LidarPoint> pa, pb, po, pa2;
  const auto T = pose({40, 0, 0}, 0.0);
  a.scan(T, pa);
  b.scan(T, pb);
  other.scan(T, po);
  a.scan(T, pa2);
  ASSERT_EQ(pa.size(), pb.size());
  int same_other = 0, same_next = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].x, pb[i].x);
    EXPECT_EQ(pa[i].z, pb[i].z);
    same_other += pa[i].x == po[i].x && pa[i].y == po[i].y;
    same_next += pa[i].x == pa2[i].x && pa[i].y == pa2[i].y;
  }
  EXPECT_LT(same_other, 100);  // another seed, other noise
  EXPECT_LT(same_next, 100);   // the next scan draws fresh noise
}

TEST(Lidar, RejectsBadConfig) {
  sensors::LidarConfig c;
  c.rings = 0;
  EXPECT_THROW(sensors::Lidar(c, cylinder().mesh()), std::invalid_argument);
  c = {};
  c.min_range_m = 5.0;
  c.max_range_m = 2.0;
  EXPECT_THROW(sensors::Lidar(c, cylinder().mesh()), std::invalid_argument);
  c = {};
  c.range_noise_std_m = -1;
  EXPECT_THROW(sensors::Lidar(c, cylinder().mesh()), std::invalid_argument);
}

TEST(Lidar, MountOffset) {
  const Eigen::Isometry3d T_W_B = pose({10, 2, 3}, M_PI / 2);
  const Eigen::Isometry3d T_W_L = sensors::lidarPose(T_W_B);
  EXPECT_TRUE(T_W_L.translation().isApprox(Eigen::Vector3d(10, 2, 3.15)));
  EXPECT_TRUE(T_W_L.linear().isApprox(T_W_B.linear()));
}

TEST(Lidar, ScanInTheDefaultWorld) {
  // Smoke test in lava-tube.yaml from the start pose: ranges are physical, the
  // points lie on the mesh (re-cast with the world's own ray query), and only
  // a few rays (up the skylight shaft, far along the tube) miss.
  const world::World w = world::World::fromYaml(std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/lava-tube.yaml");
  sensors::LidarConfig c;
  c.range_noise_std_m = 0.0;
  sensors::Lidar lidar(c, w.mesh());
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.translation() = w.startPosition();
  const Eigen::Isometry3d T_W_L = sensors::lidarPose(T_W_B);
  std::vector<sensors::LidarPoint> pts;
  lidar.scan(T_W_L, pts);
  EXPECT_GT(static_cast<int>(pts.size()), lidar.rayCount() * 9 / 10);
  for (std::size_t i = 0; i < pts.size(); i += 37) {
    const Eigen::Vector3d p_L(pts[i].x, pts[i].y, pts[i].z);
    const double range = p_L.norm();
    EXPECT_GE(range, c.min_range_m);
    EXPECT_LE(range, c.max_range_m);
    const auto t = w.castRay(T_W_L.translation(), T_W_L.linear() * (p_L / range), 200.0);
    ASSERT_TRUE(t.has_value());
    EXPECT_NEAR(*t, range, 1e-3 * range + 1e-3);
  }
}
