// Holds with the APF on fresh scans (paper Sec. "Collision avoidance"), flown
// against the simulator's dynamics, lidar (10 Hz) and estimator noise, no DDS
// (tube_flight.hpp). A hold's reference used to be p_ref = hold + F_r(p): it
// moved with the vehicle by dF_r/dp, several times 1 between the walls of a
// 6 m wide tube off its axis, and the hold swung in a limit cycle. The stack
// now holds at the equilibrium p* = hold + F_r(p*) of each scan
// (docs/control.md, "Holds").
#include <gtest/gtest.h>

#include <cstdio>

#include "tube_flight.hpp"

namespace {

using mcq::autonomy::FlightStackConfig;
using mcq::mission::CommandKind;
using mcq::mission::Phase;
using mcq::testing::MotionStats;
using mcq::testing::TubeFlight;

// The hold reference taken at the vehicle (hold + F_r(p)) and rho from the
// body origin: the alternative the equilibrium hold is compared with.
FlightStackConfig holdAtTheVehicleRhoFromBody() {
  FlightStackConfig c;
  c.apf_hold_at_equilibrium = false;
  c.apf_from_sensor = false;
  return c;
}

struct HoldRun {
  Eigen::Vector3d pause_W = Eigen::Vector3d::Zero();
  MotionStats m;
  std::uint64_t collisions = 0;
};

// In the 6 m wide straight tube (radius 3 m, the test world's): towards a
// point 1.5 m off the axis, paused at 20 s; the motion 25-45 s.
HoldRun holdOffAxis(const FlightStackConfig& config, const char* label) {
  TubeFlight f(3.0, config);
  f.flyTo(8.0);
  const Eigen::Vector3d p = f.sim().truth().p_W;
  f.follow({p, Eigen::Vector3d(p.x() + 3.0, 1.5, 0.0)});
  f.flyTo(20.0);
  HoldRun r;
  r.pause_W = f.sim().truth().p_W;
  EXPECT_TRUE(f.stack().command(CommandKind::Pause, f.sim().time_s()).accepted);
  f.flyTo(25.0);
  f.flyTo(45.0, [&](const auto& s) { r.m.add(s); });
  EXPECT_EQ(f.stack().phase(), Phase::Paused);
  r.collisions = f.sim().collisions();
  const auto pp = r.m.peakToPeak();
  std::printf("%s: paused at y %.3f z %.3f; 25-45 s: y %.3f..%.3f, peak-to-peak x %.3f y %.3f z %.3f m, "
              "speed max %.3f rms %.3f m/s, collisions %llu\n",
              label, r.pause_W.y(), r.pause_W.z(), r.m.min_W.y(), r.m.max_W.y(), pp.x(), pp.y(), pp.z(),
              r.m.max_speed_m_s, r.m.rmsSpeed(), static_cast<unsigned long long>(r.collisions));
  return r;
}

constexpr double kHoldSpread_m = 0.1;    // peak-to-peak per axis over 20 s
constexpr double kHoldSpeed_m_s = 0.15;  // the estimator's noise alone gives ~0.05

TEST(ApfHold, OffTheAxisOfA6mWideTubeTheHoldIsStill) {
  const HoldRun r = holdOffAxis({}, "hold at p*");
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_LT(r.m.peakToPeak().maxCoeff(), kHoldSpread_m);
  EXPECT_LT(r.m.max_speed_m_s, kHoldSpeed_m_s);
}

// The same flight with the reference hold + F_r(p) (and rho from the body
// origin): the bounds above fail (a limit cycle of about 0.3 Hz).
TEST(ApfHold, WithFrAtTheVehicleTheSameHoldSwings) {
  const HoldRun r = holdOffAxis(holdAtTheVehicleRhoFromBody(), "hold + F_r(p)");
  ASSERT_GT(r.pause_W.y(), 0.3) << "the hold is meant to be off the axis, where dF_r/dp is steep";
  EXPECT_GT(r.m.peakToPeak().y(), 3.0 * kHoldSpread_m);
  EXPECT_GT(r.m.max_speed_m_s, 2.0 * kHoldSpeed_m_s);
}

// Paused on the axis; 5 s later an obstacle appears 1.3 m to the side of the
// hold point (a 3 m x 2 m patch of points added to every scan, 0.05 m pitch):
// the hold moves away from it, keeps the 1 m bounding sphere off it, and is
// still again.
TEST(ApfHold, AnObstacleNextToTheHoldPushesItAway) {
  TubeFlight f(3.0);
  f.flyTo(12.0);
  ASSERT_TRUE(f.stack().command(CommandKind::Pause, f.sim().time_s()).accepted);
  f.flyTo(17.0);
  const Eigen::Vector3d h = f.sim().truth().p_W;
  const double wall_y = h.y() + 1.3;
  for (int i = -30; i <= 30; ++i)
    for (int j = -20; j <= 20; ++j)
      f.extra_points_W.emplace_back(static_cast<float>(h.x() + 0.05 * i), static_cast<float>(wall_y),
                                    static_cast<float>(h.z() + 0.05 * j));
  double closest = 1e9;
  MotionStats last;
  f.flyTo(37.0, [&](const auto& s) {
    closest = std::min(closest, wall_y - s.p_W.y());
    if (f.sim().time_s() >= 32.0) last.add(s);
  });
  const Eigen::Vector3d e = f.sim().truth().p_W;
  std::printf("obstacle 1.3 m beside the hold: moved %.3f m away (y %.3f -> %.3f), closest %.3f m, "
              "last 5 s: peak-to-peak %.3f m, speed max %.3f m/s\n",
              h.y() - e.y(), h.y(), e.y(), closest, last.peakToPeak().maxCoeff(), last.max_speed_m_s);
  EXPECT_EQ(f.stack().phase(), Phase::Paused);
  EXPECT_EQ(f.sim().collisions(), 0u);
  EXPECT_GT(h.y() - e.y(), 0.3);  // pushed away
  EXPECT_GE(closest, 1.0);
  EXPECT_LT(last.peakToPeak().maxCoeff(), kHoldSpread_m);
  EXPECT_LT(last.max_speed_m_s, kHoldSpeed_m_s);
}


// Paused on the axis of narrower tubes (5, 4 and 3 m wide), where both walls
// lie well inside r_F: at the simulated lidar's density (the ring's points
// lie ~5 mm apart along a wall 1.5 m away) F_r is saturated from each side.
// Held at p* (asserted): still, no collision. As before (printed; asserted
// only to be worse): the hold swung from side to side by about 1.9 m in the
// 4 and 5 m tubes, and in the 3 m one F_r at the body origin, 0.15 m below
// the lidar, pushed it down onto the floor.
HoldRun holdOnAxis(double radius_m, const FlightStackConfig& config, const char* label) {
  TubeFlight f(radius_m, config);
  f.flyTo(12.0);
  HoldRun r;
  r.pause_W = f.sim().truth().p_W;
  EXPECT_TRUE(f.stack().command(CommandKind::Pause, f.sim().time_s()).accepted);
  f.flyTo(17.0);
  f.flyTo(37.0, [&](const auto& s) { r.m.add(s); });
  r.collisions = f.sim().collisions();
  const auto pp = r.m.peakToPeak();
  std::printf("%s, tube radius %.1f m: 17-37 s: y %.3f..%.3f z %.3f..%.3f, peak-to-peak x %.3f y %.3f z %.3f m, "
              "speed max %.3f rms %.3f m/s, collisions %llu\n",
              label, radius_m, r.m.min_W.y(), r.m.max_W.y(), r.m.min_W.z(), r.m.max_W.z(), pp.x(), pp.y(), pp.z(),
              r.m.max_speed_m_s, r.m.rmsSpeed(), static_cast<unsigned long long>(r.collisions));
  return r;
}

TEST(ApfHold, OnTheAxisOfNarrowerTubesTheHoldIsStill) {
  for (double radius : {2.5, 2.0, 1.5}) {
    const HoldRun r = holdOnAxis(radius, {}, "hold at p*");
    EXPECT_EQ(r.collisions, 0u) << radius;
    EXPECT_LT(r.m.peakToPeak().y(), kHoldSpread_m) << radius;
    EXPECT_LT(r.m.peakToPeak().z(), 2.0 * kHoldSpread_m) << radius;
    EXPECT_LT(r.m.max_speed_m_s, 2.0 * kHoldSpeed_m_s) << radius;
    EXPECT_GT(r.m.min_W.z(), -radius + 1.0) << radius;  // the bounding sphere off the floor
    const HoldRun b = holdOnAxis(radius, holdAtTheVehicleRhoFromBody(), "hold + F_r(p)");
    EXPECT_TRUE(b.m.peakToPeak().y() > 0.5 || b.m.min_W.z() < -radius + 0.5) << radius;
  }
}

// Path following keeps F_r at the vehicle (the paper's form): measured here,
// not fixed (docs/control.md, "Loop gain"). Along the axis at 0.8 m/s: the
// lateral spread between 8 m after the start and x = 30 m. Asserted: no
// collision, the path flown to its end.
void followAlong(double radius_m, double y_path_m) {
  TubeFlight f(radius_m);
  f.flyTo(8.0);
  const Eigen::Vector3d p = f.sim().truth().p_W;
  f.follow({p, Eigen::Vector3d(p.x() + 2.0, y_path_m, 0.0), Eigen::Vector3d(36.0, y_path_m, 0.0)});
  MotionStats m;
  f.flyTo(75.0, [&](const auto& s) {
    if (s.p_W.x() > p.x() + 8.0 && s.p_W.x() < 30.0) m.add(s);
  });
  const auto pp = m.peakToPeak();
  std::printf("path at y = %.1f m, tube radius %.1f m: y %.3f..%.3f z %.3f..%.3f (peak-to-peak %.3f %.3f m), "
              "speed max %.3f m/s, end x %.2f\n",
              y_path_m, radius_m, m.min_W.y(), m.max_W.y(), m.min_W.z(), m.max_W.z(), pp.y(), pp.z(),
              m.max_speed_m_s, f.sim().truth().p_W.x());
  EXPECT_EQ(f.sim().collisions(), 0u);
  EXPECT_GT(f.sim().truth().p_W.x(), 34.5);
}

TEST(ApfHold, FollowingAPathAlongTubes) {
  followAlong(3.0, 0.0);
  followAlong(3.0, 1.5);
  followAlong(2.5, 0.0);
}

}  // namespace
