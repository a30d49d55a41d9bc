// The comparison metrics on runs whose answers are known by construction.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "report/comparison.hpp"
#include "report/run_metrics.hpp"

namespace mcq::ground {
namespace {

// A mission sampled at 10 Hz: 5 s idle on the pad (not part of the run), 10 s
// take-off, then exploring at a constant 0.8 m/s along +x for 700 s, then homing.
std::string missionCsv() {
  std::string s =
      "t_s,phase,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,yaw_rad,forward_speed_m_s,accel_m_s2,explored_volume_m3,"
      "distance_from_base_m,energy_used_J,repositions\n";
  for (int i = 0; i <= 8000; ++i) {
    const double t = 0.1 * i;
    const char* phase = t < 5.0 ? "idle" : t < 15.0 ? "takeoff" : t < 715.0 ? "explore" : "homing";
    const double tm = std::max(0.0, t - 15.0);
    const double x = 0.8 * std::min(tm, 700.0);
    const double v = t >= 15.0 && t < 715.0 ? 0.8 : 0.0;
    const double vol = 20.0 * std::max(0.0, t - 5.0);  // grows from the start: 20 m^3/s
    char row[256];
    std::snprintf(row, sizeof row, "%.1f,%s,%.3f,0,1.5,%.3f,0,0,0,%.3f,0,%.3f,%.3f,%.1f,%d\n", t, phase, x, v, v, vol,
                  x, 100.0 * std::max(0.0, t - 5.0), t > 400.0 ? 2 : 0);
    s += row;
  }
  return s;
}

// The paper's acceleration samples are the signed change of forward velocity
// between samples over dT: a vehicle that speeds up at +0.2 m/s^2 and slows
// down at -0.4 m/s^2 gives those two values (the 3-D |dv/dt| would give only
// positive ones); yaw turned and the energy spent while yawing are integrated.
TEST(RunMetrics, ForwardAccelerationIsSignedAndYawEnergyIsShared) {
  // 10 Hz: 0-10 s cruise at 0.5 m/s heading +x, 10-15 s speed up to 1.5 m/s,
  // 15-17.5 s slow down to 0.5 m/s, then cruise; from 20 s to 30 s the
  // vehicle turns at 0.5 rad/s (power 300 W then, 200 W otherwise).
  std::string csv = "t_s,phase,x_m,y_m,z_m,yaw_rad,forward_speed_m_s,energy_used_J\n";
  double x = 0.0, e = 0.0, yaw = 0.0;
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.1 * i;
    const double v = t <= 10.0 ? 0.5 : t <= 15.0 ? 0.5 + 0.2 * (t - 10.0) : t <= 17.5 ? 1.5 - 0.4 * (t - 15.0) : 0.5;
    if (i > 0) {
      const bool turning = t > 20.0 + 1e-9 && t <= 30.0 + 1e-9;
      if (turning) yaw += 0.05;
      e += (turning ? 300.0 : 200.0) * 0.1;
      x += v * 0.1;
    }
    char row[160];
    std::snprintf(row, sizeof row, "%.1f,explore,%.4f,0,1.5,%.6f,%.6f,%.3f\n", t, x, std::remainder(yaw, 2 * M_PI), v, e);
    csv += row;
  }
  const auto run = seriesFromTable(parseCsv(csv), "signed", "signed.csv");
  ASSERT_EQ(run.fwd_accel_m_s2.size(), run.t_s.size());
  EXPECT_TRUE(std::isnan(run.fwd_accel_m_s2[0]));
  EXPECT_NEAR(run.fwd_accel_m_s2[120], 0.2, 1e-6);   // t = 12 s
  EXPECT_NEAR(run.fwd_accel_m_s2[160], -0.4, 1e-6);  // t = 16 s
  EXPECT_NEAR(run.fwd_accel_m_s2[50], 0.0, 1e-9);
  const auto m = computeRunMetrics(run);
  EXPECT_NEAR(m.fwd_accel.max, 0.2, 1e-6);
  EXPECT_NEAR(m.fwd_accel.p05, -0.4, 1e-6) << "decelerations are negative samples";
  // 75 of 400 changes are accelerating or braking.
  EXPECT_NEAR(m.fwd_accel_near_zero_frac, 325.0 / 400.0, 1e-9);
  ASSERT_TRUE(m.yaw_total_rad);
  EXPECT_NEAR(*m.yaw_total_rad, 5.0, 1e-3) << "10 s at 0.5 rad/s, across the +-pi wrap";
  ASSERT_TRUE(m.yaw_time_frac);
  EXPECT_NEAR(*m.yaw_time_frac, 10.0 / 40.0, 1e-9);
  ASSERT_TRUE(m.yaw_energy_frac);
  EXPECT_NEAR(*m.yaw_energy_frac, 3000.0 / (3000.0 + 6000.0), 1e-6);
  const std::string table = metricsCsv({m});
  EXPECT_NE(table.find("fwd_accel_near_zero_frac,yaw_total_rad,yaw_time_frac,yaw_energy_frac,source"), std::string::npos);
}

TEST(RunMetrics, KnownMissionGivesItsFigures) {
  const auto run = seriesFromTable(parseCsv(missionCsv()), "ours", "mission.csv");
  ASSERT_EQ(run.t_s.front(), 0.0) << "time starts with the mission, not on the pad";
  EXPECT_NEAR(run.t_s.back(), 795.0, 1e-9);
  EXPECT_TRUE(run.notes.empty()) << run.notes.front();
  const auto m = computeRunMetrics(run);
  EXPECT_EQ(m.samples, 7951u);
  EXPECT_NEAR(m.duration_s, 795.0, 1e-9);
  EXPECT_NEAR(m.exploring_s, 700.0, 0.11);
  ASSERT_TRUE(m.explored_final_m3);
  EXPECT_NEAR(*m.explored_final_m3, 20.0 * 795.0, 1e-6);
  ASSERT_TRUE(m.explored_at_600s_m3);
  EXPECT_NEAR(*m.explored_at_600s_m3, 12000.0, 1e-6);
  EXPECT_FALSE(m.explored_at_900s_m3) << "the mission is shorter than 15 minutes";
  EXPECT_NEAR(m.max_distance_m, 560.0, 1e-6);
  EXPECT_NEAR(m.path_length_m, 560.0, 1e-6);
  EXPECT_NEAR(m.forward.mean, 0.8, 1e-9);
  EXPECT_NEAR(m.forward.stddev, 0.0, 1e-9);
  EXPECT_EQ(m.near_hover_frac, 0.0);
  EXPECT_EQ(m.low_accel_frac, 1.0);
  ASSERT_TRUE(m.energy_used_J);
  EXPECT_NEAR(*m.energy_used_J, 79500.0, 1e-6);
  ASSERT_TRUE(m.energy_per_m3_J);
  EXPECT_NEAR(*m.energy_per_m3_J, 5.0, 1e-9);
  ASSERT_TRUE(m.repositions);
  EXPECT_EQ(*m.repositions, 2.0);
}

TEST(RunMetrics, StopAndGoShowsInTheNearHoverShare) {
  // Explore 10 s, hover 10 s, explore 10 s...: half the exploring samples near hover.
  std::string s = "t_s,phase,x_m,y_m,z_m,forward_speed_m_s\n";
  double x = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const bool moving = (i / 100) % 2 == 0;
    const double v = moving ? 1.0 : 0.02;
    x += 0.1 * v;
    s += std::to_string(0.1 * i) + ",explore," + std::to_string(x) + ",0,1," + std::to_string(v) + "\n";
  }
  const auto m = computeRunMetrics(seriesFromTable(parseCsv(s), "stop-and-go", "s.csv"));
  EXPECT_NEAR(m.near_hover_frac, 0.5, 1e-9);
  EXPECT_NEAR(m.forward.mean, 0.51, 1e-9);
  EXPECT_NEAR(m.forward.median, 0.02, 1e-9) << "nearest rank: a value that occurred";
  EXPECT_NEAR(m.forward.max, 1.0, 1e-12);
  EXPECT_FALSE(m.explored_final_m3);
}

TEST(RunMetrics, ForeignRunWithPositionsOnlyIsDerivedAndSaysSo) {
  // Another planner's run exported with positions and heading only: a 0.5 m/s
  // flight along y with the nose along y, so the forward velocity is +0.5.
  std::string s = "t_s,x_m,y_m,z_m,yaw_rad\n";
  for (int i = 0; i <= 100; ++i)
    s += std::to_string(1.0 * i) + ",2," + std::to_string(0.5 * i) + ",1," + std::to_string(M_PI / 2) + "\n";
  const auto run = seriesFromTable(parseCsv(s), "other", "other.csv");
  EXPECT_EQ(run.notes.size(), 6u);  // phase, velocity, forward, accel, volume, distance
  const auto m = computeRunMetrics(run);
  EXPECT_NEAR(m.forward.mean, 0.5, 1e-6);
  EXPECT_NEAR(m.max_distance_m, 50.0, 1e-9) << "distance from the first sample";
  EXPECT_NEAR(m.exploring_s, 100.0, 1e-9) << "without phases every sample counts";
  EXPECT_NEAR(m.accel.max, 0.0, 1e-6);
}

TEST(RunMetrics, BadRunsAreNamedErrors) {
  EXPECT_THROW(
      {
        try {
          seriesFromTable(parseCsv("t_s,x_m,y_m\n0,0,0\n1,1,1\n"), "r", "bad.csv");
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("bad.csv: missing column 'z_m'"), std::string::npos) << e.what();
          throw;
        }
      },
      std::runtime_error);
  EXPECT_THROW(seriesFromTable(parseCsv("t_s,phase,x_m,y_m,z_m\n0,idle,0,0,0\n1,idle,0,0,0\n"), "r", "idle.csv"),
               std::runtime_error);
  EXPECT_THROW(loadRun("/nonexistent/run", "r"), std::runtime_error);
  // A cut last row and rows out of order are left out, not fatal.
  const auto r = seriesFromTable(parseCsv("t_s,x_m,y_m,z_m\n0,0,0,0\n1,1,0,0\n0.5,9,9,9\n2,2,0,0\n3,"), "r", "c.csv");
  EXPECT_EQ(r.t_s.size(), 3u);
}

TEST(RunMetrics, SampleStatsAndInterpolation) {
  const auto s = sampleStats({4.0, 1.0, NAN, 3.0, 2.0, INFINITY});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_NEAR(s.stddev, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_EQ(sampleStats({}).n, 0u);
  EXPECT_DOUBLE_EQ(*valueAt({0, 10}, {0, 100}, 2.5), 25.0);
  EXPECT_FALSE(valueAt({0, 10}, {0, 100}, 11.0));
}

TEST(Comparison, RunSpecsAndTables) {
  EXPECT_EQ(parseRunSpec("ours=/tmp/a").label, "ours");
  EXPECT_EQ(parseRunSpec("ours=/tmp/a").path, "/tmp/a");
  EXPECT_EQ(parseRunSpec("/tmp/x=y/run").path, "/tmp/x=y/run") << "'=' inside a path is not a label";
  EXPECT_TRUE(parseRunSpec("/tmp/x=y/run").label.empty());
  EXPECT_THROW(parseRunSpec("=/tmp/a"), std::runtime_error);
  EXPECT_THROW(parseRunSpec("a,b=/tmp/a"), std::runtime_error);
  const auto run = seriesFromTable(parseCsv(missionCsv()), "ours", "mission.csv");
  const auto m = computeRunMetrics(run);
  const auto table = parseCsv(metricsCsv({m}));
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0][*table.column("label")], "ours");
  EXPECT_EQ(table.rows[0][*table.column("explored_at_600s_m3")], "12000.0");
  EXPECT_EQ(table.rows[0][*table.column("explored_at_900s_m3")], "nan");
  EXPECT_EQ(table.rows[0][*table.column("source")], "mission.csv");
  const auto md = metricsMarkdown({m}, {run});
  EXPECT_NE(md.find("| ours | 795.0 | 700."), std::string::npos) << md;
  const auto series = parseCsv(seriesCsv(run));
  EXPECT_EQ(series.rows.size(), run.t_s.size());
}

}  // namespace
}  // namespace mcq::ground
