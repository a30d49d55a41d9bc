// mcq_ground compare's library: two recorded runs in, tables and figures out.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "report/comparison.hpp"
#include "report/csv_reader.hpp"
#include "report/run_files.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;

class CompareRuns : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mcq_gnd_cmp_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "fast");
    fs::create_directories(dir / "slow");
  }
  void TearDown() override { fs::remove_all(dir); }
  // A run directory as mcq_scenario leaves it (telemetry.csv only here).
  void writeRun(const fs::path& run, double speed) {
    auto tel = openTelemetryCsv(run.string());
    for (int i = 0; i <= 1300; ++i) {
      TelemetrySample s;
      s.t_s = 0.5 * i;
      s.phase = i < 4 ? "takeoff" : i < 1200 ? "explore" : "homing";
      s.x_m = speed * s.t_s;
      s.z_m = 1.5;
      s.forward_speed_m_s = speed;
      s.explored_volume_m3 = 30.0 * speed * s.t_s;
      s.distance_from_base_m = s.x_m;
      s.energy_used_J = 400.0 * s.t_s;
      tel.append(toCsvFields(s));
    }
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  fs::path dir;
};

TEST_F(CompareRuns, WritesTablesAndFiguresForEveryRun) {
  writeRun(dir / "fast", 1.5);
  writeRun(dir / "slow", 0.8);
  const auto out = dir / "cmp";
  const auto res = buildComparison({{(dir / "fast").string(), "", ""}, {(dir / "slow").string(), "baseline", ""}},
                                   out.string());
  ASSERT_EQ(res.metrics.size(), 2u);
  EXPECT_EQ(res.metrics[0].label, "fast") << "default label: the directory name";
  EXPECT_EQ(res.metrics[1].label, "baseline");
  EXPECT_NEAR(*res.metrics[0].explored_at_600s_m3, 30.0 * 1.5 * 600.0, 1e-6);
  EXPECT_NEAR(*res.metrics[1].explored_at_600s_m3, 30.0 * 0.8 * 600.0, 1e-6);
  const auto table = readCsvFile(res.csv_path);
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[1][*table.column("forward_mean_m_s")], "0.8000");
  EXPECT_NE(slurp(res.markdown_path).find("| baseline |"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(out / "series" / "run2.csv"));
  if (!res.html_path.empty()) {
    for (const char* png : {"cmp_explored_volume.png", "cmp_distance_from_base.png", "cmp_forward_velocity.png",
                            "cmp_forward_velocity_hist.png", "cmp_acceleration_hist.png", "cmp_trajectories.png"})
      EXPECT_GT(fs::file_size(out / png), 2000u) << png;
    const auto html = slurp(res.html_path);
    EXPECT_NE(html.find("<td>baseline</td>"), std::string::npos);
  } else {
    GTEST_SKIP() << "tables checked; figures not drawn: " << res.figures_error;
  }
}

TEST_F(CompareRuns, BadRunIsNamedAndNothingIsWritten) {
  writeRun(dir / "fast", 1.5);
  const auto out = dir / "cmp";
  try {
    buildComparison({{(dir / "fast").string(), "", ""}, {(dir / "slow").string(), "", ""}}, out.string());
    FAIL() << "a run directory without records must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("slow"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "comparison.csv"));
  EXPECT_THROW(buildComparison({{(dir / "fast").string(), "a", ""}, {(dir / "fast").string(), "a", ""}}, out.string()),
               std::runtime_error);
}

}  // namespace
}  // namespace mcq::ground
