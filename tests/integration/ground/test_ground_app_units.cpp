// The DDS-free pieces of ground/app: map reassembly, sample validation, the
// derived telemetry columns, the end-of-mission rule, the record sink, the
// child-process helper and the mission runner's argument handling.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dds/domain_lock.hpp"

#include "app/map_assembler.hpp"
#include "app/process.hpp"
#include "app/record_sink.hpp"
#include "app/scenario_runner.hpp"
#include "app/telemetry.hpp"
#include "test_files.hpp"

namespace mcq::ground::app {
namespace {

namespace fs = std::filesystem;
using mission::Phase;

MapChunkView chunk(std::uint32_t index, std::uint32_t count, const std::vector<std::uint8_t>& data,
                   std::uint32_t id = 7, const std::string& issuer = "ground-1") {
  MapChunkView v;
  v.request_id = id;
  v.issuer = issuer;
  v.index = index;
  v.count = count;
  v.resolution_m = 0.2;
  v.data = &data;
  return v;
}

TEST(MapAssembler, ReassemblesOutOfOrderAndIgnoresOthersAndDuplicates) {
  const std::vector<std::uint8_t> a{1, 2}, b{3}, c{4, 5, 6};
  MapAssembler m(7, "ground-1");
  EXPECT_EQ(m.add(chunk(2, 3, c)), MapAssembler::Status::Accepted);
  EXPECT_EQ(m.add(chunk(0, 3, a, 8)), MapAssembler::Status::Ignored);               // other request
  EXPECT_EQ(m.add(chunk(0, 3, a, 7, "ground-2")), MapAssembler::Status::Ignored);   // other issuer
  EXPECT_EQ(m.add(chunk(2, 3, c)), MapAssembler::Status::Ignored);                  // resend
  EXPECT_EQ(m.add(chunk(0, 3, a)), MapAssembler::Status::Accepted);
  EXPECT_FALSE(m.complete());
  EXPECT_EQ(m.add(chunk(1, 3, b)), MapAssembler::Status::Complete);
  EXPECT_EQ(m.bytes(), (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_DOUBLE_EQ(m.resolution_m(), 0.2);
}

TEST(MapAssembler, ReportsInconsistentChunksInWords) {
  const std::vector<std::uint8_t> d{1};
  {
    MapAssembler m(7, "ground-1");
    EXPECT_EQ(m.add(chunk(0, 0, d)), MapAssembler::Status::Error);
    EXPECT_NE(m.error().find("no map"), std::string::npos);
  }
  {
    MapAssembler m(7, "ground-1");
    m.add(chunk(0, 2, d));
    EXPECT_EQ(m.add(chunk(1, 3, d)), MapAssembler::Status::Error);
    EXPECT_NE(m.error().find("count 3"), std::string::npos) << m.error();
  }
  {
    MapAssembler m(7, "ground-1");
    EXPECT_EQ(m.add(chunk(5, 2, d)), MapAssembler::Status::Error);
    EXPECT_NE(m.error().find("index 5"), std::string::npos) << m.error();
  }
  {
    MapAssembler::Config cfg;
    cfg.max_chunk_bytes = 2;
    MapAssembler m(7, "ground-1", cfg);
    const std::vector<std::uint8_t> big{1, 2, 3};
    EXPECT_EQ(m.add(chunk(0, 1, big)), MapAssembler::Status::Error);
  }
}

TEST(Telemetry, FirstInvalidFieldIsNamed) {
  StatusSample s;
  s.battery_soc = 0.5;
  EXPECT_FALSE(firstInvalidField(s));
  s.power_W = std::nan("");
  EXPECT_EQ(firstInvalidField(s).value_or(""), "power_W");
  s.power_W = 1.0;
  s.v_W.y() = INFINITY;
  EXPECT_EQ(firstInvalidField(s).value_or(""), "v_W");
  s.v_W.y() = 0.0;
  s.battery_soc = 3.0;  // finite but impossible
  EXPECT_EQ(firstInvalidField(s).value_or(""), "battery_soc");
  s.battery_soc = 0.5;
  s.goal_valid = false;
  s.goal_W.x() = std::nan("");  // ignored without a goal
  EXPECT_FALSE(firstInvalidField(s));
  BatterySample b;
  b.soc = 0.5;
  b.capacity_J = std::nan("");
  EXPECT_EQ(firstInvalidField(b).value_or(""), "capacity_J");
}

TEST(Telemetry, DerivativesUseFiniteDifferencesAndWrapYaw) {
  Derivatives d;
  StatusSample s;
  s.t_s = 1.0;
  s.yaw_rad = 3.1;
  auto v = d.update(s);
  EXPECT_EQ(v.accel_m_s2, 0.0);
  s.t_s = 1.5;
  s.v_W = {0.3, 0.4, 0.0};  // |dv| = 0.5 in 0.5 s
  s.yaw_rad = -3.1;         // +0.0832 rad across +-pi, not -6.2
  v = d.update(s);
  EXPECT_NEAR(v.accel_m_s2, 1.0, 1e-12);
  EXPECT_NEAR(v.yaw_rate_rad_s, (2 * M_PI - 6.2) / 0.5, 1e-9);
  v = d.update(s);  // same stamp again: no division by zero
  EXPECT_EQ(v.accel_m_s2, 0.0);
}

TEST(Telemetry, MissionEndsWhenLandedAfterFlightOrAborted) {
  MissionEndDetector a;
  EXPECT_FALSE(a.update(Phase::Idle));
  EXPECT_FALSE(a.update(Phase::Landed));  // never flew: not an end
  EXPECT_FALSE(a.update(Phase::TakeOff));
  EXPECT_FALSE(a.update(Phase::Homing));
  EXPECT_TRUE(a.update(Phase::Landed));
  EXPECT_EQ(a.endPhase(), Phase::Landed);
  MissionEndDetector b;
  EXPECT_TRUE(b.update(Phase::Aborted));
  EXPECT_EQ(b.endPhase(), Phase::Aborted);
}

TEST(Telemetry, ToTelemetryMarksMissingGoalAsNan) {
  StatusSample s;
  s.phase = Phase::Homing;
  s.p_W = {1, 2, 3};
  auto t = toTelemetry(s, {});
  EXPECT_EQ(t.phase, "homing");
  EXPECT_EQ(t.y_m, 2.0);
  EXPECT_TRUE(std::isnan(t.goal_x_m));
  s.goal_valid = true;
  s.goal_W = {4, 5, 6};
  EXPECT_EQ(toTelemetry(s, {}).goal_z_m, 6.0);
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mcq_ground_units_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

using RecordSinkTest = TempDir;

TEST_F(RecordSinkTest, RowsAreOnDiskBeforeTheSinkIsGone) {
  RecordSink sink(dir_.string());
  StatusSample s;
  s.t_s = 1.0;
  s.phase = Phase::Explore;
  s.battery_soc = 0.9;
  sink.onStatus(s);
  s.t_s = 2.0;
  s.energy_used_J = std::nan("");
  sink.onStatus(s);  // refused
  EventSample e{1.5, 3, "flight", "info", "phase", "explore, then home"};
  sink.onEvent(e);
  // Read back while the sink is alive: flushed per row.
  const auto tel = testing::readCsv((dir_ / "telemetry.csv").string());
  ASSERT_EQ(tel.size(), 2u);
  EXPECT_EQ(tel[1][1], "explore");
  const auto ev = testing::readCsv((dir_ / "events.csv").string());
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[1][3], "invalid_sample");
  EXPECT_NE(ev[1][4].find("energy_used_J"), std::string::npos);
  EXPECT_EQ(ev[2][4], "explore, then home");
  EXPECT_EQ(sink.invalidSamples(), 1u);
  EXPECT_FALSE(sink.missionEnded());
}

TEST_F(RecordSinkTest, ARepublishedSampleIsNotANewRow) {
  RecordSink sink(dir_.string());
  StatusSample s;
  s.phase = Phase::Idle;
  s.goal_W = Eigen::Vector3d::Constant(std::nan(""));  // no goal: NaN in both copies
  for (std::uint32_t seq = 1; seq <= 5; ++seq) {  // alive while waiting: same reading, new seq
    s.seq = seq;
    sink.onStatus(s);
  }
  s.seq = 6;
  s.phase = Phase::TakeOff;  // same stamp, another reading: a row
  sink.onStatus(s);
  s.seq = 7;
  s.t_s = 0.5;
  sink.onStatus(s);
  s.seq = 8;
  s.t_s = 1.0;
  s.p_W.z() = 0.2;
  sink.onStatus(s);
  // The idle announcements before the start are not rows (what they carry
  // depends on when the plan arrived); take-off at the same stamp is the
  // first row, then two more.
  EXPECT_EQ(sink.statusRows(), 3u);
  BatterySample b{0.0, 1.0, 0.0, 216000.0, 10.0};
  for (int i = 0; i < 4; ++i) sink.onBattery(b);  // the first step re-offered
  b.t_s = 0.1;
  sink.onBattery(b);
  b.power_W = 11.0;  // same stamp, another value: kept
  sink.onBattery(b);
  EXPECT_EQ(sink.batteryRows(), 3u);
  const auto rows = testing::readCsv((dir_ / "telemetry.csv").string());
  ASSERT_EQ(rows.size(), 4u);  // the header and three rows
  EXPECT_EQ(rows[1][1], "takeoff");
}

using ProcessTest = TempDir;

TEST_F(ProcessTest, ExitCodesLogsAndEnvironment) {
  const std::string log = (dir_ / "child.log").string();
  SpawnSpec spec{"/bin/sh", {"-c", "echo out-$MCQ_TEST_VALUE; echo err >&2; exit 3"}, log,
                 {{"MCQ_TEST_VALUE", "42"}}};
  EXPECT_EQ(runToEnd(spec, 10.0), 3);
  const auto text = testing::readAll(log);
  EXPECT_NE(text.find("out-42"), std::string::npos) << text;
  EXPECT_NE(text.find("err"), std::string::npos) << text;
}

TEST_F(ProcessTest, StopEndsAHangingChild) {
  Child c = Child::spawn({"/bin/sleep", {"30"}, "", {}});
  EXPECT_TRUE(c.running());
  EXPECT_FALSE(c.waitFor(0.05));
  EXPECT_EQ(c.stop(5.0), 128 + 15);  // SIGTERM
  EXPECT_THROW(Child::spawn({"/nonexistent/mcq_sim", {}, "", {}}), ProcessError);
}

using ScenarioArgs = TempDir;

TEST_F(ScenarioArgs, OverridesReplaceScenarioValues) {
  Scenario s;
  s.world = "/a/world.yaml";
  s.seed = 1;
  s.wall_time_limit_s = 100;
  ScenarioOptions o;
  EXPECT_EQ(applyOverrides(s, o).seed, 1u);
  const auto world = dir_ / "other.yaml";
  std::ofstream(world) << "x: 1\n";
  o.world_override = world.string();
  o.seed = 9;
  o.wall_limit_s = 20.0;
  const auto r = applyOverrides(s, o);
  EXPECT_EQ(r.world, world.string());
  EXPECT_EQ(r.seed, 9u);
  EXPECT_EQ(r.wall_time_limit_s, 20.0);
  o.world_override = (dir_ / "missing.yaml").string();
  EXPECT_THROW(applyOverrides(s, o), std::runtime_error);
  o.world_override.clear();
  o.wall_limit_s = -1.0;
  EXPECT_THROW(applyOverrides(s, o), std::runtime_error);
}

TEST(ScenarioRunner, DomainRunDirAndLayout) {
  // Two reservations never share a domain (the lock is per open file, also
  // within one process); the ground tests' range is used.
  const auto a = dds::reserveDomain(201, 232), b = dds::reserveDomain(201, 232);
  ASSERT_TRUE(a && b);
  EXPECT_NE(*a, *b);
  EXPECT_GE(std::min(*a, *b), 201);
  EXPECT_LE(std::max(*a, *b), 232);
  EXPECT_FALSE(dds::reserveDomain(5, 4)) << "an empty range";
  EXPECT_EQ(defaultRunDir("/base", "two branch", 0), "/base/runs/two_branch-19700101T000000Z");
  const auto l = RunLayout::at("/r");
  EXPECT_EQ(l.map_bt, "/r/map.bt");
  EXPECT_EQ(l.sim_log, "/r/logs/sim.log");
  EXPECT_EQ(l.flight_dir, "/r/flight");
  EXPECT_EQ(l.report_html, "/r/report.html");
}

using LastPhase = TempDir;

TEST_F(LastPhase, ReadsThePhaseOfTheLastRow) {
  const auto f = (dir_ / "telemetry.csv").string();
  EXPECT_EQ(lastPhase(f), "");
  std::ofstream(f) << "t_s,phase,mission_time_s\n1,explore,1\n2,landed,2\n";
  EXPECT_EQ(lastPhase(f), "landed");
}

TEST(ScenarioRunner, SummaryNamesOutcomeExitCodesAndPaths) {
  RunSummary s;
  s.scenario_name = "default";
  s.seed = 5;
  s.outcome = "landed";
  s.clean = true;
  s.layout = RunLayout::at("/r");
  s.domain = 15;
  s.steps = {{"sim", "MCQ_DOMAIN=15 mcq_sim --world w --domain 15", 0},
             {"map", "MCQ_DOMAIN=15 mcq_ground map get --domain 157", std::nullopt}};
  const auto text = formatSummary(s);
  // The domain is the machine's: symbolic here, literal in machine.txt.
  EXPECT_NE(text.find("command_sim: MCQ_DOMAIN=$DOMAIN mcq_sim --world w --domain $DOMAIN\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("command_map: MCQ_DOMAIN=$DOMAIN mcq_ground map get --domain 157\n"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("dds_domain"), std::string::npos) << text;
  const auto machine = formatMachine(s);
  EXPECT_NE(machine.find("dds_domain: 15\n"), std::string::npos) << machine;
  EXPECT_NE(machine.find("command_sim: MCQ_DOMAIN=15 mcq_sim --world w --domain 15\n"), std::string::npos)
      << machine;
  EXPECT_NE(text.find("scenario: default\n"), std::string::npos);
  EXPECT_NE(text.find("seed: 5\n"), std::string::npos);
  EXPECT_NE(text.find("outcome: landed\n"), std::string::npos);
  EXPECT_NE(text.find("exit_sim: 0\n"), std::string::npos);
  EXPECT_NE(text.find("exit_map: not run\n"), std::string::npos);
  EXPECT_NE(text.find("map_bt: /r/map.bt\n"), std::string::npos);
}

}  // namespace
}  // namespace mcq::ground::app
