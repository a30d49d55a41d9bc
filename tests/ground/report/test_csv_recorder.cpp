#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "report/csv_recorder.hpp"
#include "report/run_files.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;

class CsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mcq_gnd_csv_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  static std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  fs::path dir;
};

TEST_F(CsvTest, EachRowIsOnDiskBeforeTheRecorderDies) {
  const fs::path p = dir / "t.csv";
  CsvRecorder rec(p.string(), {"t_s", "phase", "x_m"});
  EXPECT_EQ(slurp(p), "t_s,phase,x_m\n");  // header flushed at once
  rec.append(std::vector<std::string>{"0.5", "explore", "1.25"});
  EXPECT_EQ(slurp(p), "t_s,phase,x_m\n0.5,explore,1.25\n");
  rec.append(std::vector<double>{1.0, 2.0, -3.5});
  EXPECT_EQ(slurp(p), "t_s,phase,x_m\n0.5,explore,1.25\n1,2,-3.5\n");
  EXPECT_EQ(rec.rows(), 2u);
}

TEST_F(CsvTest, QuotesTextFields) {
  EXPECT_EQ(CsvRecorder::quote("plain"), "plain");
  EXPECT_EQ(CsvRecorder::quote("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvRecorder::quote("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvRecorder::quote("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvRecorder::quote(" padded"), "\" padded\"");
  EXPECT_EQ(CsvRecorder::quote(""), "");
  const fs::path p = dir / "e.csv";
  CsvRecorder rec(p.string(), eventColumns());
  EventRecord e{12.5, "flight", "warning", "plan_rejected", "max_speed_m_s: must be in (0, 3], got 5"};
  rec.append(toCsvFields(e));
  EXPECT_EQ(slurp(p),
            "t_s,source,severity,code,text\n"
            "12.5,flight,warning,plan_rejected,\"max_speed_m_s: must be in (0, 3], got 5\"\n");
}

TEST_F(CsvTest, NumbersRoundTripAndSpecialValues) {
  EXPECT_EQ(CsvRecorder::formatNumber(0.1), "0.1");
  EXPECT_EQ(CsvRecorder::formatNumber(123456.789), "123456.789");
  EXPECT_EQ(CsvRecorder::formatNumber(NAN), "nan");
  EXPECT_EQ(CsvRecorder::formatNumber(-INFINITY), "-inf");
  EXPECT_NEAR(std::stod(CsvRecorder::formatNumber(M_PI)), M_PI, 1e-9);
}

TEST_F(CsvTest, WrongRowWidthAndBadPathAreErrors) {
  CsvRecorder rec((dir / "w.csv").string(), {"a", "b"});
  EXPECT_THROW(rec.append(std::vector<double>{1.0}), CsvError);
  EXPECT_THROW(rec.append(std::vector<std::string>{"1", "2", "3"}), CsvError);
  EXPECT_EQ(rec.rows(), 0u);
  try {
    CsvRecorder bad((dir / "no" / "such" / "dir" / "x.csv").string(), {"a"});
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("x.csv"), std::string::npos);
  }
  EXPECT_THROW(CsvRecorder((dir / "y.csv").string(), {}), CsvError);
}

TEST_F(CsvTest, TelemetryHelpersUseTheAgreedColumns) {
  auto rec = openTelemetryCsv((dir / "run").string());
  ASSERT_EQ(telemetryColumns().size(), 25u);
  EXPECT_EQ(telemetryColumns().front(), "t_s");
  EXPECT_EQ(telemetryColumns().back(), "rejected_samples");
  TelemetrySample s;
  s.t_s = 3.0;
  s.phase = "explore";
  s.explored_volume_m3 = 42.5;
  rec.append(toCsvFields(s));
  const std::string text = slurp(dir / "run" / kTelemetryCsv);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t_s,phase,mission_time_s,x_m,y_m,z_m,vx_m_s,vy_m_s,"
            "vz_m_s,yaw_rad,forward_speed_m_s,accel_m_s2,yaw_rate_rad_s,battery_soc,"
            "energy_used_J,power_W,explored_volume_m3,distance_from_base_m,goal_x_m,goal_y_m,"
            "goal_z_m,frontiers_direct,frontiers_indirect,repositions,rejected_samples");
  EXPECT_NE(text.find("\n3,explore,0,"), std::string::npos);
  EXPECT_NE(text.find(",42.5,"), std::string::npos);
}

TEST_F(CsvTest, MovedRecorderKeepsWriting) {
  const fs::path p = dir / "m.csv";
  CsvRecorder a(p.string(), {"x"});
  CsvRecorder b = std::move(a);
  b.append(std::vector<double>{7.0});
  EXPECT_EQ(slurp(p), "x\n7\n");
}

}  // namespace
}  // namespace mcq::ground
