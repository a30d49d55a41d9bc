#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "report/report.hpp"
#include "report/run_files.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;

class BuildReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mcq_gnd_rep_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  void requireTools() {
    std::string why;
    if (!reportToolsAvailable(ReportConfig{}, why)) GTEST_SKIP() << "report tools absent: " << why;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  // A synthetic 200 s mission: out along x at 0.8 m/s, volume growing, energy at 400 W.
  void writeRun(bool with_map) {
    auto tel = openTelemetryCsv(dir.string());
    for (int i = 0; i <= 400; ++i) {
      TelemetrySample s;
      s.t_s = 0.5 * i;
      s.phase = i < 10 ? "takeoff" : i < 360 ? "explore" : "homing";
      s.mission_time_s = s.t_s;
      s.x_m = i < 360 ? 0.4 * i : 0.4 * (720 - i);
      s.y_m = std::sin(0.02 * i);
      s.z_m = 1.5;
      s.forward_speed_m_s = 0.8 + 0.05 * std::sin(0.3 * i);
      s.accel_m_s2 = 0.1 * std::cos(0.3 * i);
      s.battery_soc = 1.0 - s.t_s / 2000.0;
      s.energy_used_J = 400.0 * s.t_s;
      s.power_W = 400.0;
      s.explored_volume_m3 = 10.0 * s.t_s;
      s.distance_from_base_m = std::fabs(s.x_m);
      s.goal_x_m = s.x_m + 5.0;
      s.repositions = i / 100;
      tel.append(toCsvFields(s));
    }
    auto ev = openEventsCsv(dir.string());
    ev.append(toCsvFields(EventRecord{0.0, "flight", "info", "phase", "start: plan 'default' v1"}));
    ev.append(toCsvFields(EventRecord{180.0, "flight", "info", "phase", "time budget <reached>, \"homing\""}));
    if (with_map) {
      CsvRecorder map((dir / kMapPointsCsv).string(), {"x_m", "y_m", "z_m"});
      for (int i = 0; i < 200; ++i) {
        map.append(std::vector<double>{0.8 * i, 3.0, 1.0});
        map.append(std::vector<double>{0.8 * i, -3.0, 1.0});
      }
    }
  }
  fs::path dir;
};

TEST_F(BuildReport, WritesHtmlAndAllFigures) {
  requireTools();
  writeRun(true);
  std::string out, err;
  const int rc = buildReport(dir.string(), out, err);
  ASSERT_EQ(rc, kReportOk) << err;
  EXPECT_EQ(fs::path(out), dir / kReportHtml);
  for (const char* png : {"explored_volume.png", "distance_from_base.png", "forward_velocity.png",
                          "forward_velocity_hist.png", "acceleration_hist.png", "energy.png",
                          "trajectory_top.png"}) {
    ASSERT_TRUE(fs::is_regular_file(dir / png)) << png;
    std::ifstream f(dir / png, std::ios::binary);
    char magic[8] = {};
    f.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
    EXPECT_GT(fs::file_size(dir / png), 2000u) << png;
  }
  const std::string html = slurp(out);
  EXPECT_NE(html.find("<img src='trajectory_top.png'"), std::string::npos);
  EXPECT_NE(html.find("Max distance from base</th><td>144.0 m"), std::string::npos) << html;
  EXPECT_NE(html.find("Explored volume (final)</th><td>2000 m^3"), std::string::npos);
  EXPECT_NE(html.find("Energy used</th><td>80000 J"), std::string::npos);
  EXPECT_NE(html.find("Final phase</th><td>homing"), std::string::npos);
  EXPECT_NE(html.find("Homing began at</th><td>t = 180.0 s"), std::string::npos);
  EXPECT_NE(html.find("time budget &lt;reached&gt;, &quot;homing&quot;"), std::string::npos);
  EXPECT_EQ(html.find("no map_points.csv"), std::string::npos);
}

TEST_F(BuildReport, WithoutMapSaysSo) {
  requireTools();
  writeRun(false);
  std::string out, err;
  ASSERT_EQ(buildReport(dir.string(), out, err), kReportOk) << err;
  EXPECT_NE(slurp(out).find("no map_points.csv"), std::string::npos);
}

TEST_F(BuildReport, MissingOrEmptyTelemetryIsAClearError) {
  std::string out, err;
  EXPECT_EQ(buildReport((dir / "nope").string(), out, err), kReportBadInput);
  EXPECT_NE(err.find("does not exist"), std::string::npos) << err;
  EXPECT_EQ(buildReport(dir.string(), out, err), kReportBadInput);
  EXPECT_NE(err.find("no telemetry.csv"), std::string::npos) << err;
  std::ofstream(dir / kTelemetryCsv).close();
  EXPECT_EQ(buildReport(dir.string(), out, err), kReportBadInput);
  EXPECT_NE(err.find("empty"), std::string::npos) << err;
  { auto tel = openTelemetryCsv(dir.string()); }
  EXPECT_EQ(buildReport(dir.string(), out, err), kReportBadInput);
  EXPECT_NE(err.find("no rows"), std::string::npos) << err;
  EXPECT_TRUE(out.empty());
}

TEST_F(BuildReport, ScriptErrorIsOneLineNotATraceback) {
  requireTools();
  {
    std::ofstream f(dir / kTelemetryCsv);
    f << "t_s,x_m\nabc,1\n";  // no numeric time at all
  }
  std::string out, err;
  EXPECT_EQ(buildReport(dir.string(), out, err), kReportScriptFailed);
  EXPECT_NE(err.find("make_report: error:"), std::string::npos) << err;
  EXPECT_NE(err.find("t_s"), std::string::npos) << err;
  EXPECT_EQ(slurp(dir / "report.log").find("Traceback"), std::string::npos);
}

TEST_F(BuildReport, MissingInterpreterOrScriptIsReported) {
  writeRun(false);
  std::string out, err;
  ReportConfig c;
  c.python = "/nonexistent/python3";
  EXPECT_EQ(buildReport(dir.string(), c, out, err), kReportNoTools);
  EXPECT_NE(err.find("/nonexistent/python3"), std::string::npos) << err;
  c = ReportConfig{};
  c.script = "/nonexistent/make_report.py";
  EXPECT_EQ(buildReport(dir.string(), c, out, err), kReportNoTools);
  EXPECT_NE(err.find("not found"), std::string::npos) << err;
}

}  // namespace
}  // namespace mcq::ground
