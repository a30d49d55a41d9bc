// The runner's progress line: the telemetry tail it reads, the line it
// renders, and when it prints (lines off a terminal, in place on one, none
// with --quiet). No DDS: rows are written here as the recorder writes them.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "app/run_progress.hpp"
#include "report/run_files.hpp"

namespace mcq::ground::app {
namespace {

namespace fs = std::filesystem;

class RunProgress : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcq_run_progress_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    csv_ = (dir_ / "telemetry.csv").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  void header() {
    std::ofstream out(csv_, std::ios::trunc);
    const auto& c = telemetryColumns();
    for (std::size_t i = 0; i < c.size(); ++i) out << (i ? "," : "") << c[i];
    out << "\n";
  }
  // A row as the recorder writes it; `newline` false: still being written.
  void row(double t, const std::string& phase, double volume, double soc, bool newline = true) {
    TelemetrySample s;
    s.t_s = t;
    s.mission_time_s = t - 2.0;
    s.phase = phase;
    s.explored_volume_m3 = volume;
    s.battery_soc = soc;
    const auto f = toCsvFields(s);
    std::ofstream out(csv_, std::ios::app);
    for (std::size_t i = 0; i < f.size(); ++i) out << (i ? "," : "") << f[i];
    if (newline) out << "\n";
  }
  static std::string readBack(std::FILE* f) {
    std::fflush(f);
    std::rewind(f);
    std::string s;
    for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
    return s;
  }

  fs::path dir_;
  std::string csv_;
};

TEST_F(RunProgress, NoRowYetIsNothing) {
  EXPECT_FALSE(lastTelemetryRow(csv_));  // no file
  header();
  EXPECT_FALSE(lastTelemetryRow(csv_));  // the header alone
}

TEST_F(RunProgress, ReadsTheLastCompleteRowOnly) {
  header();
  row(10.0, "takeoff", 0.0, 0.99);
  row(20.0, "explore", 1234.5, 0.9);
  row(30.0, "explore", 2000.0, 0.8, /*newline=*/false);  // being written
  const auto s = lastTelemetryRow(csv_);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->t_s, 20.0);
  EXPECT_DOUBLE_EQ(s->mission_time_s, 18.0);
  EXPECT_EQ(s->phase, "explore");
  EXPECT_NEAR(s->explored_volume_m3, 1234.5, 1e-6);
  EXPECT_NEAR(s->battery_soc, 0.9, 1e-9);
}

TEST_F(RunProgress, ReadsTheTailOfALongFile) {
  header();
  for (int i = 0; i < 2000; ++i) row(i * 0.1, "explore", i, 0.5);
  ASSERT_GT(fs::file_size(csv_), 100000u);
  const auto s = lastTelemetryRow(csv_);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->t_s, 199.9, 1e-9);
  EXPECT_NEAR(s->explored_volume_m3, 1999.0, 1e-9);
}

TEST_F(RunProgress, RendersBudgetPhaseVolumeBatteryWallAndSpeedUp) {
  ProgressSample s;
  s.mission_time_s = 312.4;
  s.phase = "explore";
  s.explored_volume_m3 = 37723.6;
  s.battery_soc = 0.781;
  EXPECT_EQ(renderProgress(s, 900.0, 41.2, 7.56),
            "mission 312/900 s  explore  37724 m3  battery 78 %  wall 41 s  7.6x real time");
  EXPECT_EQ(renderProgress(s, 0.0, 41.2, 0.0), "mission 312 s  explore  37724 m3  battery 78 %  wall 41 s");
}

TEST_F(RunProgress, LinesOffATerminalOnlyWhenDueAndNew) {
  header();
  row(2.0, "takeoff", 0.0, 1.0);
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  ProgressReporter p(out, ProgressMode::kLines, csv_, 900.0, 10.0);
  p.poll(0.0);
  EXPECT_EQ(p.linesPrinted(), 1);
  row(50.0, "explore", 100.0, 0.95);
  p.poll(5.0);  // not due
  EXPECT_EQ(p.linesPrinted(), 1);
  p.poll(10.0);
  EXPECT_EQ(p.linesPrinted(), 2);
  p.poll(20.0);  // due, but nothing new
  EXPECT_EQ(p.linesPrinted(), 2);
  p.finish();
  const std::string text = readBack(out);
  std::fclose(out);
  EXPECT_NE(text.find("[progress] mission 0/900 s  takeoff  0 m3  battery 100 %  wall 0 s\n"), std::string::npos)
      << text;
  // 48 simulated s in 10 wall s.
  EXPECT_NE(text.find("[progress] mission 48/900 s  explore  100 m3  battery 95 %  wall 10 s  4.8x real time\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);
}

TEST_F(RunProgress, InPlaceOnATerminalEndsWithOneNewline) {
  header();
  row(2.0, "takeoff", 0.0, 1.0);
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  ProgressReporter p(out, ProgressMode::kInPlace, csv_, 900.0, 0.5);
  p.poll(0.0);
  p.poll(1.0);  // the same row is shown again: the wall time moves
  p.finish();
  const std::string text = readBack(out);
  std::fclose(out);
  EXPECT_EQ(p.linesPrinted(), 2);
  EXPECT_EQ(text.front(), '\r');
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  EXPECT_NE(text.find("wall 1 s"), std::string::npos) << text;
}

TEST_F(RunProgress, QuietPrintsNothing) {
  header();
  row(2.0, "takeoff", 0.0, 1.0);
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  ProgressReporter p(out, ProgressMode::kQuiet, csv_, 900.0, 0.5);
  p.poll(0.0);
  p.poll(10.0);
  p.finish();
  EXPECT_EQ(p.linesPrinted(), 0);
  EXPECT_TRUE(readBack(out).empty());
  std::fclose(out);
}

}  // namespace
}  // namespace mcq::ground::app
