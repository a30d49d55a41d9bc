// mcq_ground over real Fast DDS: the real binary against a fake flight stack
// (a DDS peer in this test process) on a domain of this test's own.
#include <cmath>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "app/process.hpp"
#include "app/telemetry.hpp"
#include "cli_harness.hpp"
#include "fake_flight.hpp"
#include "plan/plan_yaml.hpp"
#include "report/run_files.hpp"

namespace mcq::testing {
namespace {

using ground::app::StatusSample;
using mission::CommandKind;
using mission::Phase;

mission::MissionPlan testPlan() {
  mission::MissionPlan p;
  p.plan_id = "cli-test";
  p.version = 3;
  p.time_budget_s = 600.0;
  p.max_speed_m_s = 1.5;
  p.world = "lava-tube";
  return p;
}

class GroundCli : public CliTest {
 protected:
  std::string writePlan(const mission::MissionPlan& p, const std::string& name = "plan.yaml") {
    const std::string file = path(name);
    std::ofstream(file) << ground::planToYaml(p);
    return file;
  }
};

TEST_F(GroundCli, ValidateAcceptsAGoodPlan) {
  const auto r = run({"validate", writePlan(testPlan())});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("OK"), std::string::npos) << r.output;
}

TEST_F(GroundCli, ValidateNamesFieldAndLineOfEveryIssue) {
  auto p = testPlan();
  p.max_speed_m_s = 7.0;              // above 3 m/s
  p.exploration.n_neighbours = 40;    // above 26
  const auto r = run({"validate", writePlan(p)});
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("max_speed_m_s (line "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exploration.n_neighbours (line "), std::string::npos) << r.output;
}

TEST_F(GroundCli, ValidateMissingFileIsAnErrorInWords) {
  const auto r = run({"validate", path("nope.yaml")});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("nope.yaml"), std::string::npos) << r.output;
}

TEST_F(GroundCli, UploadAcceptedDeliversTheSamePlan) {
  FakeFlight flight(testDomain(), {});
  const auto plan = testPlan();
  const auto r = run({"upload", writePlan(plan), "--timeout", "15"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("accepted"), std::string::npos) << r.output;
  const auto got = flight.plans();
  ASSERT_FALSE(got.empty());
  EXPECT_TRUE(mission::samePlanContent(got.back(), plan));
}

TEST_F(GroundCli, UploadTwiceIsHarmless) {
  FakeFlight flight(testDomain(), {});
  const std::string file = writePlan(testPlan());
  // The second upload first sees the latched ack of the first, then the fresh one.
  const auto r1 = run({"upload", file, "--timeout", "15"});
  const auto r2 = run({"upload", file, "--timeout", "15"});
  EXPECT_EQ(r1.code, 0) << r1.output;
  EXPECT_EQ(r2.code, 0) << r2.output;
  EXPECT_EQ(r2.output.find("earlier upload"), std::string::npos) << r2.output;
  EXPECT_GE(flight.plans().size(), 2u);
}

TEST_F(GroundCli, UploadAnswerIsTheFreshOneNotTheLatchedOldOne) {
  // The ack topic is latched: the second upload first sees the ack of the
  // first, which said "accepted"; the flight rejects the changed content.
  FakeFlightConfig cfg;
  cfg.use_supervisor = true;
  FakeFlight flight(testDomain(), cfg);
  auto plan = testPlan();
  const auto first = run({"upload", writePlan(plan, "a.yaml"), "--timeout", "15"});
  EXPECT_EQ(first.code, 0) << first.output;
  plan.max_speed_m_s = 0.8;  // same id and version, other content
  const auto second = run({"upload", writePlan(plan, "b.yaml"), "--timeout", "15"});
  EXPECT_EQ(second.code, 1) << second.output;
  EXPECT_NE(second.output.find("bump the version"), std::string::npos) << second.output;
}

TEST_F(GroundCli, UploadRejectedPrintsTheFlightsReason) {
  FakeFlightConfig cfg;
  cfg.accept_plans = false;
  cfg.plan_reject_reason = "max_speed_m_s: 1.5 m/s is above this vehicle's limit";
  FakeFlight flight(testDomain(), cfg);
  const auto r = run({"upload", writePlan(testPlan()), "--timeout", "15"});
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("rejected: max_speed_m_s: 1.5 m/s is above"), std::string::npos) << r.output;
}

TEST_F(GroundCli, UploadOfAnInvalidPlanNeverLeavesTheGround) {
  FakeFlight flight(testDomain(), {});
  auto p = testPlan();
  p.time_budget_s = -5.0;
  const auto r = run({"upload", writePlan(p), "--timeout", "5"});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("time_budget_s"), std::string::npos) << r.output;
  EXPECT_TRUE(flight.plans().empty());
}

TEST_F(GroundCli, UploadWithNoFlightStackExits3InWords) {
  const auto r = run({"upload", writePlan(testPlan()), "--timeout", "1"});
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("no flight stack answered within 1 s"), std::string::npos) << r.output;
}

TEST_F(GroundCli, EveryCommandIsAcknowledged) {
  FakeFlight flight(testDomain(), {});
  const std::vector<std::pair<std::string, CommandKind>> all{
      {"start", CommandKind::Start}, {"pause", CommandKind::Pause}, {"resume", CommandKind::Resume},
      {"home", CommandKind::Home},   {"land", CommandKind::Land},   {"abort", CommandKind::Abort}};
  for (const auto& [name, kind] : all) {
    std::vector<std::string> args{name, "--timeout", "15"};
    if (kind == CommandKind::Start) args.insert(args.end(), {"--plan-id", "p", "--plan-version", "3"});
    const auto r = run(args);
    EXPECT_EQ(r.code, 0) << name << ": " << r.output;
    EXPECT_NE(r.output.find("command '" + name + "' accepted"), std::string::npos) << r.output;
  }
  const auto got = flight.commands();
  ASSERT_EQ(got.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(got[i].kind, all[i].second);
    EXPECT_EQ(got[i].issuer.rfind("ground-", 0), 0u) << got[i].issuer;
    EXPECT_NE(got[i].command_id, 0u);
    // Sequence numbers keep increasing across ground processes; the expiry
    // is the flight's mission time (none reported: 0) plus 30 s.
    if (i > 0) {
      EXPECT_GT(got[i].sequence, got[i - 1].sequence);
    }
    EXPECT_EQ(got[i].expires_t_ns, 30000000000LL);
    EXPECT_EQ(got[i].plan_id, i == 0 ? "p" : "");
    EXPECT_EQ(got[i].plan_version, i == 0 ? 3u : 0u);
  }
  // Separate processes: separate issuers; ids are unique anyway.
  EXPECT_NE(got[0].issuer, got[1].issuer);
}

TEST_F(GroundCli, AStartMustNameThePlanItStarts) {
  FakeFlight flight(testDomain(), {});
  const auto r = run({"start", "--timeout", "5"});
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("start must name the plan it starts"), std::string::npos) << r.output;
  const auto v = run({"start", "--plan-id", "p", "--timeout", "5"});
  EXPECT_EQ(v.code, 1) << v.output;
  EXPECT_NE(v.output.find("--plan-version"), std::string::npos) << v.output;
  // From a plan file: its id and version.
  const auto f = run({"start", "--plan", writePlan(testPlan()), "--timeout", "15", "--valid-for", "5"});
  EXPECT_EQ(f.code, 0) << f.output;
  const auto got = flight.commands();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].plan_id, testPlan().plan_id);
  EXPECT_EQ(got[0].plan_version, testPlan().version);
  EXPECT_EQ(got[0].expires_t_ns, 5000000000LL);
}

TEST_F(GroundCli, DomainOptionBeforeOrAfterTheSubcommand) {
  FakeFlight flight(testDomain(), {});
  const std::string d = std::to_string(testDomain());
  EXPECT_EQ(run({"--domain", d, "pause", "--timeout", "15"}).code, 0);
  EXPECT_EQ(run({"resume", "--timeout", "15", "--domain", d}).code, 0);
  EXPECT_EQ(flight.commands().size(), 2u);
}

TEST_F(GroundCli, RejectedCommandPrintsTheReason) {
  FakeFlightConfig cfg;
  cfg.reject[CommandKind::Start] = "start rejected: no plan accepted";
  FakeFlight flight(testDomain(), cfg);
  const auto r = run({"start", "--plan-id", "p", "--plan-version", "1", "--timeout", "15"});
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("start rejected: no plan accepted"), std::string::npos) << r.output;
}

TEST_F(GroundCli, CommandNotAcknowledgedExits3AndIsNeverAssumed) {
  FakeFlightConfig cfg;
  cfg.answer_commands = false;
  FakeFlight flight(testDomain(), cfg);
  // 5 s: a reliable sample that races the match is repaired at the next
  // heartbeat (3 s by default), so the command does arrive within it.
  const auto r = run({"start", "--plan-id", "p", "--plan-version", "1", "--timeout", "5"});
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("command 'start' not acknowledged within 5 s"), std::string::npos) << r.output;
  EXPECT_EQ(flight.commands().size(), 1u);  // it was sent, just not answered
}

TEST_F(GroundCli, CommandWithNoFlightStackExits3) {
  const auto r = run({"land", "--timeout", "1"});
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("command 'land' not acknowledged within 1 s"), std::string::npos) << r.output;
}

StatusSample status(double t_s, Phase phase, double x, double vx, double soc) {
  StatusSample s;
  s.t_s = t_s;
  s.seq = static_cast<std::uint32_t>(t_s);
  s.phase = phase;
  s.plan_id = "cli-test";
  s.mission_time_s = t_s;
  s.time_budget_s = 600.0;
  s.battery_soc = soc;
  s.explored_volume_m3 = 10.0 * t_s;
  s.p_W = {x, 0.0, 1.5};
  s.v_W = {vx, 0.0, 0.0};
  s.goal_valid = phase == Phase::Explore;
  s.goal_W = {x + 3.0, 1.0, 1.5};
  return s;
}

TEST_F(GroundCli, RecordWritesRowsThatReadBackUntilTheEnd) {
  FakeFlight flight(testDomain(), {});
  const std::string out = path("run");
  auto rec = ground::app::Child::spawn(
      spec({"record", "--out", out, "--until-end", "--timeout", "30"}, path("record.log")));
  ASSERT_TRUE(eventually([&] { return flight.telemetryMatched(); }, 15.0)) << readAll(path("record.log"));

  const std::string tel = out + "/telemetry.csv", ev = out + "/events.csv", bat = out + "/battery.csv";
  flight.publishFlightEvent(0.5, 1, "takeoff", "take-off started");
  // Two topics: no order between them unless the first has arrived.
  ASSERT_TRUE(eventually([&] { return lineCount(ev) == 2; }));
  flight.publishSimEvent(0.7, 1, "contact", "touched \"wall\", 0.1 m/s");
  ASSERT_TRUE(eventually([&] { return lineCount(ev) == 3; }));
  flight.publishBattery(0.8, 0.99, 1000.0, 5.4e5, 420.0);
  ASSERT_TRUE(eventually([&] { return lineCount(bat) == 2; }));

  // One status at a time: the status topic keeps only the newest sample.
  const std::vector<StatusSample> seq{status(1.0, Phase::TakeOff, 0.0, 0.0, 0.98),
                                      status(2.0, Phase::Explore, 1.0, 1.0, 0.97),
                                      status(4.0, Phase::Explore, 3.0, 0.0, 0.95),
                                      status(5.0, Phase::Landed, 3.0, 0.0, 0.94)};
  flight.publishStatus(seq[0]);
  ASSERT_TRUE(eventually([&] { return lineCount(tel) == 2; }));
  flight.publishStatus(seq[1]);
  ASSERT_TRUE(eventually([&] { return lineCount(tel) == 3; }));
  auto bad = status(3.0, Phase::Explore, 2.0, 1.0, std::nan(""));
  flight.publishStatus(bad);  // refused: becomes an event row, not a telemetry row
  ASSERT_TRUE(eventually([&] { return lineCount(ev) == 4; }));
  flight.publishStatus(seq[2]);
  ASSERT_TRUE(eventually([&] { return lineCount(tel) == 4; }));
  flight.publishStatus(seq[3]);

  ASSERT_EQ(rec.waitFor(20.0), std::optional<int>(0)) << readAll(path("record.log"));
  EXPECT_NE(readAll(path("record.log")).find("mission ended (landed)"), std::string::npos);

  const auto rows = readCsv(tel);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], ground::telemetryColumns());
  const auto col = [&](const char* name) {
    const auto& h = rows[0];
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const auto& r = rows[i + 1];
    ASSERT_EQ(r.size(), rows[0].size());
    EXPECT_DOUBLE_EQ(std::stod(r[col("t_s")]), seq[i].t_s);
    EXPECT_EQ(r[col("phase")], mission::toString(seq[i].phase));
    EXPECT_DOUBLE_EQ(std::stod(r[col("x_m")]), seq[i].p_W.x());
    EXPECT_DOUBLE_EQ(std::stod(r[col("battery_soc")]), seq[i].battery_soc);
    EXPECT_DOUBLE_EQ(std::stod(r[col("explored_volume_m3")]), seq[i].explored_volume_m3);
  }
  // Derived columns: |dv|/dt between consecutive recorded samples.
  EXPECT_DOUBLE_EQ(std::stod(rows[2][col("accel_m_s2")]), 1.0);   // 0 -> 1 m/s in 1 s
  EXPECT_DOUBLE_EQ(std::stod(rows[3][col("accel_m_s2")]), 0.5);   // 1 -> 0 m/s in 2 s
  EXPECT_EQ(rows[1][col("goal_x_m")], "nan");                      // take-off: no goal
  EXPECT_DOUBLE_EQ(std::stod(rows[2][col("goal_x_m")]), 4.0);

  const auto events = readCsv(ev);
  ASSERT_EQ(events.size(), 5u);  // header, 2 received, invalid sample, end
  EXPECT_EQ(events[0], ground::eventColumns());
  EXPECT_EQ(events[1][1], "flight");
  EXPECT_EQ(events[1][3], "takeoff");
  EXPECT_EQ(events[2][1], "sim");
  EXPECT_EQ(events[2][4], "touched \"wall\", 0.1 m/s");  // quoting round-trips
  EXPECT_EQ(events[3][3], "invalid_sample");
  EXPECT_NE(events[3][4].find("battery_soc"), std::string::npos) << events[3][4];
  EXPECT_EQ(events[4][3], "record_end");

  const auto battery = readCsv(bat);
  ASSERT_EQ(battery.size(), 2u);
  EXPECT_DOUBLE_EQ(std::stod(battery[1][1]), 0.99);
}

TEST_F(GroundCli, RecordUntilEndTimesOutWithExit3) {
  FakeFlight flight(testDomain(), {});
  const auto r = run({"record", "--out", path("run"), "--until-end", "--timeout", "2"});
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("mission did not end within 2 s"), std::string::npos) << r.output;
  EXPECT_EQ(lineCount(path("run/telemetry.csv")), 1u);  // the header only
}

TEST_F(GroundCli, WatchOnceShowsTheLatchedStatus) {
  FakeFlight flight(testDomain(), {});
  flight.publishStatus(status(12.0, Phase::Explore, 5.0, 0.8, 0.78));
  const auto r = run({"watch", "--once", "--timeout", "15", "--width", "100"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("EXPLORE"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("78%"), std::string::npos) << r.output;
}

TEST_F(GroundCli, WatchOnceWithoutStatusExits3) {
  const auto r = run({"watch", "--once", "--timeout", "1"});
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("no mission status within 1 s"), std::string::npos) << r.output;
}

TEST_F(GroundCli, WatchShowsLinkLostAfterThreeSeconds) {
  FakeFlight flight(testDomain(), {});
  flight.publishStatus(status(12.0, Phase::Explore, 5.0, 0.8, 0.78));
  // No further status: 3 s after it the display must say so. (The latched
  // sample itself may take up to a heartbeat period, 3 s, to arrive.)
  const auto r = run({"watch", "--lines", "--timeout", "10", "--width", "100"});
  EXPECT_EQ(r.code, 0) << r.output;
  const auto first = r.output.find("EXPLORE");
  const auto lost = r.output.find("LINK LOST");
  ASSERT_NE(first, std::string::npos) << r.output;
  ASSERT_NE(lost, std::string::npos) << r.output;
  EXPECT_LT(first, lost);
}

std::vector<std::uint8_t> randomBytes(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::uint8_t> b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng() & 0xff);
  return b;
}

TEST_F(GroundCli, MapGetWritesTheSameBytes) {
  FakeFlightConfig cfg;
  cfg.map_bytes = randomBytes(600 * 1024 + 17, 42);  // 3 chunks, sent last first
  FakeFlight flight(testDomain(), cfg);
  const auto r = run({"map", "get", path("map.bt"), "--timeout", "20"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("in 3 chunks"), std::string::npos) << r.output;
  const std::string got = readAll(path("map.bt"));
  ASSERT_EQ(got.size(), cfg.map_bytes.size());
  EXPECT_TRUE(std::equal(got.begin(), got.end(), cfg.map_bytes.begin(),
                         [](char a, std::uint8_t b) { return static_cast<std::uint8_t>(a) == b; }));
  EXPECT_EQ(flight.mapRequests(), 1);
}

TEST_F(GroundCli, MapGetWritesOccupiedVoxelsAsPcd) {
  octomap::OcTree tree(0.2);
  int occupied = 0;
  for (int i = 0; i < 5; ++i) {
    tree.updateNode(octomap::point3d(0.1f + 0.2f * static_cast<float>(i), 0.1f, 0.1f), true);
    ++occupied;
  }
  tree.updateNode(octomap::point3d(3.1f, 3.1f, 0.1f), false);  // free: not exported
  std::stringstream bt;
  tree.writeBinary(bt);
  const std::string s = bt.str();
  FakeFlightConfig cfg;
  cfg.map_bytes.assign(s.begin(), s.end());
  FakeFlight flight(testDomain(), cfg);
  const auto r = run({"map", "get", path("map.bt"), "--pcd", path("map.pcd"), "--xyz", path("map.xyz"),
                      "--timeout", "20"});
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string pcd = readAll(path("map.pcd"));
  EXPECT_NE(pcd.find("POINTS " + std::to_string(occupied) + "\n"), std::string::npos) << pcd.substr(0, 300);
  EXPECT_NE(pcd.find("DATA binary"), std::string::npos);
  EXPECT_EQ(lineCount(path("map.xyz")), static_cast<std::size_t>(occupied));
}

TEST_F(GroundCli, MapGetWithNoFlightStackExits3) {
  const auto r = run({"map", "get", path("map.bt"), "--timeout", "1"});
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_FALSE(fs::exists(path("map.bt")));
}

TEST_F(GroundCli, ReportOfAMissingTelemetryIsAnErrorInWords) {
  fs::create_directories(path("empty_run"));
  const auto r = run({"report", path("empty_run")});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("telemetry"), std::string::npos) << r.output;
}

TEST_F(GroundCli, UnknownSubcommandFails) {
  const auto r = run({"fly-to-the-moon"});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(r.output.empty());
  EXPECT_EQ(run({}).code, 2);
}

}  // namespace
}  // namespace mcq::testing
