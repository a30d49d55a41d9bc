// Holds and path following in narrow tubes with the APF on fresh scans
// (paper Sec. "Collision avoidance"), flown against the simulator's
// dynamics, lidar (10 Hz) and estimator noise, no DDS (tube_flight.hpp).
#include <gtest/gtest.h>

#include <cstdio>

#include "tube_flight.hpp"

namespace {

using mcq::mission::CommandKind;
using mcq::mission::Phase;
using mcq::testing::MotionStats;
using mcq::testing::TubeFlight;

// Take off to the axis, pause at t_pause and hold; the motion from 5 s after
// the pause to 25 s after it.
MotionStats holdInTube(double radius_m, double t_pause = 12.0) {
  TubeFlight f(radius_m);
  f.flyTo(t_pause);
  EXPECT_EQ(f.stack().phase(), Phase::Explore);
  EXPECT_TRUE(f.stack().command(CommandKind::Pause, f.sim().time_s()).accepted);
  f.flyTo(t_pause + 5.0);
  MotionStats m;
  f.flyTo(t_pause + 25.0, [&](const auto& s) { m.add(s); });
  EXPECT_EQ(f.stack().phase(), Phase::Paused);
  EXPECT_EQ(f.sim().collisions(), 0u);
  const auto pp = m.peakToPeak();
  std::printf("hold, tube radius %.1f m: peak-to-peak x %.3f y %.3f z %.3f m, speed max %.3f rms %.3f m/s\n",
              radius_m, pp.x(), pp.y(), pp.z(), m.max_speed_m_s, m.rmsSpeed());
  return m;
}

TEST(ApfHold, HoldInA3mWideTube) { holdInTube(1.5); }

TEST(ApfHold, HoldInA6mWideTube) { holdInTube(3.0); }

// Follows the axis at the plan speed; the lateral and vertical spread while cruising.
MotionStats followTube(double radius_m, double speed_m_s) {
  TubeFlight f(radius_m, {}, speed_m_s);
  f.flyTo(10.0);
  const Eigen::Vector3d p = f.sim().truth().p_W;
  f.follow({Eigen::Vector3d(p.x(), 0, 0), Eigen::Vector3d(36.0, 0, 0)});
  MotionStats m;
  double t_end = 10.0;
  f.flyTo(60.0, [&](const auto& s) {
    if (s.p_W.x() > p.x() + 6.0 && s.p_W.x() < 30.0) {
      m.add(s);
      t_end = f.sim().time_s();
    }
  });
  EXPECT_EQ(f.sim().collisions(), 0u);
  const auto pp = m.peakToPeak();
  std::printf("path, tube radius %.1f m at %.1f m/s: y %.3f..%.3f z %.3f..%.3f (p-p %.3f %.3f), speed max %.3f, "
              "cruise ended %.1f s\n",
              radius_m, speed_m_s, m.min_W.y(), m.max_W.y(), m.min_W.z(), m.max_W.z(), pp.y(), pp.z(),
              m.max_speed_m_s, t_end);
  return m;
}

TEST(ApfHold, PathIn3mWideTube) { followTube(1.5, 0.8); }
TEST(ApfHold, PathIn6mWideTube) { followTube(3.0, 0.8); }
TEST(ApfHold, PathIn6mWideTubeFast) { followTube(3.0, 1.5); }

}  // namespace
