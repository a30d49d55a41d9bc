// Store and forward end to end: a lockstep mission of the straight tube with
// mcq_sim, mcq_flight and `mcq_ground record` as separate processes. The
// recorder is killed (SIGKILL) early in the mission; the flight declares its
// ground link lost (the heartbeats stop) and explores on; a new recorder on
// the same run directory (--append) asks the flight's store for what it
// missed. At the end telemetry.csv holds every status the flight sent (its
// own status_log.csv) and events.csv every flight event (its own
// events.csv), each exactly once and in order, the link's loss and return
// among them, and the files were appended to, never truncated.
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/process.hpp"
#include "report/csv_reader.hpp"
#include "test_domain.hpp"
#include "test_files.hpp"

namespace mcq::testing {
namespace {

namespace fs = std::filesystem;
using ground::CsvTable;
using ground::readCsvFile;
using ground::app::Child;
using ground::app::SpawnSpec;

std::size_t rowsOf(const std::string& path) {
  if (!fs::exists(path)) return 0;
  return readCsvFile(path).rows.size();
}

class RecorderRestart : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = (fs::temp_directory_path() / ("mcq_recorder_restart_" + std::to_string(::getpid()))).string();
    fs::remove_all(run_);
    fs::create_directories(run_ + "/logs");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(run_);
  }
  SpawnSpec spec(const std::string& exe, std::vector<std::string> args, const std::string& log) const {
    return {exe, std::move(args), run_ + "/logs/" + log,
            {{"MCQ_DOMAIN", std::to_string(testDomain())}, {"MCQ_SECURITY", "off"}}};
  }
  Child recorder(bool append, const std::string& log) {
    std::vector<std::string> a{"record", "--out", run_, "--until-end", "--timeout", "400", "--no-mcap"};
    if (append) a.push_back("--append");
    return Child::spawn(spec(MCQ_GROUND_EXE, a, log));
  }
  int ground(std::vector<std::string> args, double timeout_s) {
    return ground::app::runToEnd(spec(MCQ_GROUND_EXE, std::move(args), "ground.log"), timeout_s);
  }
  std::string run_;
};

TEST_F(RecorderRestart, KilledRecorderRestartedFindsEveryStatusAndEventOnceAndInOrder) {
  const std::string src = MCQ_SOURCE_DIR;
  const std::string plan = src + "/tests/scenarios/plans/short-straight.yaml";
  Child rec1 = recorder(false, "record1.log");
  Child sim = Child::spawn(spec(MCQ_SIM_EXE,
                                {"--world", src + "/simulator/worlds/straight.yaml", "--seed", "3", "--duration",
                                 "120", "--record", run_ + "/sim", "--peer-timeout", "120"},
                                "sim.log"));
  Child flight = Child::spawn(spec(MCQ_FLIGHT_EXE, {"--log-dir", run_ + "/flight"}, "flight.log"));
  ASSERT_EQ(ground({"upload", plan, "--timeout", "60"}, 90.0), 0) << readAll(run_ + "/logs/ground.log");
  int start = -1;
  ASSERT_TRUE(eventually(
      [&] {
        start = ground({"start", "--plan", plan, "--timeout", "15"}, 30.0);
        return start != 1;  // rejected until the flight has a state: asked again
      },
      90.0));
  ASSERT_EQ(start, 0) << readAll(run_ + "/logs/ground.log");

  const std::string tel = run_ + "/telemetry.csv", ev = run_ + "/events.csv";
  const std::string status_log = run_ + "/flight/status_log.csv", flight_events = run_ + "/flight/events.csv";
  ASSERT_TRUE(eventually([&] { return rowsOf(tel) >= 8; }, 120.0)) << readAll(run_ + "/logs/record1.log");
  ASSERT_EQ(::kill(rec1.pid(), SIGKILL), 0);
  ASSERT_TRUE(rec1.waitFor(10.0));
  const std::string tel_at_kill = readAll(tel), ev_at_kill = readAll(ev);
  const std::size_t sent_at_kill = rowsOf(status_log);

  // The flight notices: no heartbeat for lost_after_s (5 s) of mission time.
  ASSERT_TRUE(eventually([&] { return readAll(flight_events).find("ground_link_lost") != std::string::npos; }, 120.0))
      << readAll(run_ + "/logs/flight.log");
  Child rec2 = recorder(true, "record2.log");
  const auto code = rec2.waitFor(400.0);
  ASSERT_EQ(code, std::optional<int>(0)) << readAll(run_ + "/logs/record2.log");
  flight.stop(10.0);
  sim.stop(10.0);

  // Never truncated: the first recorder's rows are still the start of each file.
  const std::string tel_end = readAll(tel), ev_end = readAll(ev);
  EXPECT_EQ(tel_end.compare(0, tel_at_kill.size(), tel_at_kill), 0);
  EXPECT_EQ(ev_end.compare(0, ev_at_kill.size(), ev_at_kill), 0);

  // Telemetry: the flight's statuses from the first that is not idle to the
  // end of the mission (landed), a re-published reading once.
  const CsvTable sent = readCsvFile(status_log), got = readCsvFile(tel);
  ASSERT_GT(sent.rows.size(), sent_at_kill + 10) << "the mission went on while no recorder ran";
  std::vector<std::vector<std::string>> expect;
  bool airborne = false;
  for (const auto& r : sent.rows) {
    const std::vector<std::string> key{r[1], r[2], r[4], r[5], r[6], r[7], r[8]};  // t, phase, x, y, z, soc, volume
    if (expect.empty() && key[1] == "idle") continue;
    if (!expect.empty() && expect.back() == key) continue;
    expect.push_back(key);
    if (key[1] != "idle" && key[1] != "landed") airborne = true;
    if (airborne && key[1] == "landed") break;
  }
  ASSERT_EQ(expect.back()[1], "landed");
  const auto col = [&](const char* n) { return *got.column(n); };
  ASSERT_EQ(got.rows.size(), expect.size()) << tel_end;
  for (std::size_t i = 0; i < expect.size(); ++i) {
    const auto& r = got.rows[i];
    const std::vector<std::string> key{r[col("t_s")], r[col("phase")], r[col("x_m")], r[col("y_m")],
                                       r[col("z_m")], r[col("battery_soc")], r[col("explored_volume_m3")]};
    ASSERT_EQ(key, expect[i]) << "telemetry row " << i + 1;
  }

  // Events: the flight's own record, in order, once, up to the mission's end.
  const CsvTable own = readCsvFile(flight_events), rec = readCsvFile(ev);
  std::vector<std::string> recorded;
  for (const auto& r : rec.rows)
    if (r[1] == "flight") recorded.push_back(r[3] + ": " + r[4]);
  std::vector<std::string> logged;
  std::size_t end_index = 0;
  for (const auto& r : own.rows) {
    logged.push_back(r[1] + ": " + r[2]);
    if (r[1] == "mission_end" && end_index == 0) end_index = logged.size();
  }
  ASSERT_GT(end_index, 0u) << "no mission_end in the flight's events";
  ASSERT_GE(recorded.size(), end_index);
  ASSERT_LE(recorded.size(), logged.size());
  for (std::size_t i = 0; i < recorded.size(); ++i) ASSERT_EQ(recorded[i], logged[i]) << "flight event " << i + 1;
  const auto has = [&](const std::string& prefix) {
    for (const auto& e : recorded)
      if (e.rfind(prefix + ":", 0) == 0) return true;
    return false;
  };
  EXPECT_TRUE(has("ground_link_lost"));
  EXPECT_TRUE(has("ground_link_restored"));
  EXPECT_NE(readAll(run_ + "/logs/record2.log").find("asking the flight's store"), std::string::npos);
}

// A recorder that finds no flight stack for a while joins the DDS domain
// again (dds::Node::rejoin, --rejoin-after) as often as it takes, and a
// flight stack that comes up after it is recorded whole: every status the
// flight kept on board up to the mission's end is in telemetry.csv.
TEST_F(RecorderRestart, ARecorderAloneRejoinsTheDomainAndThenRecordsEveryStatus) {
  const std::string src = MCQ_SOURCE_DIR;
  const std::string plan = src + "/tests/scenarios/plans/short-straight.yaml";
  const std::string tel = run_ + "/telemetry.csv", ev = run_ + "/events.csv";
  Child rec = Child::spawn(spec(MCQ_GROUND_EXE,
                                {"record", "--out", run_, "--until-end", "--timeout", "400", "--no-mcap",
                                 "--rejoin-after", "2"},
                                "record.log"));
  const auto rejoins = [&] {
    const std::string e = readAll(ev);
    std::size_t n = 0;
    for (auto p = e.find("dds_rejoin"); p != std::string::npos; p = e.find("dds_rejoin", p + 1)) ++n;
    return n;
  };
  ASSERT_TRUE(eventually([&] { return rejoins() >= 2; }, 60.0)) << readAll(run_ + "/logs/record.log");

  Child sim = Child::spawn(spec(MCQ_SIM_EXE,
                                {"--world", src + "/simulator/worlds/straight.yaml", "--seed", "3", "--duration",
                                 "120", "--record", run_ + "/sim", "--peer-timeout", "120"},
                                "sim.log"));
  Child flight = Child::spawn(spec(MCQ_FLIGHT_EXE, {"--log-dir", run_ + "/flight"}, "flight.log"));
  ASSERT_EQ(ground({"upload", plan, "--timeout", "60"}, 90.0), 0) << readAll(run_ + "/logs/ground.log");
  int start = -1;
  ASSERT_TRUE(eventually(
      [&] {
        start = ground({"start", "--plan", plan, "--timeout", "15"}, 30.0);
        return start != 1;
      },
      90.0));
  ASSERT_EQ(start, 0) << readAll(run_ + "/logs/ground.log");
  ASSERT_EQ(rec.waitFor(400.0), std::optional<int>(0)) << readAll(run_ + "/logs/record.log");
  flight.stop(10.0);
  sim.stop(10.0);

  const CsvTable sent = readCsvFile(run_ + "/flight/status_log.csv"), got = readCsvFile(tel);
  ASSERT_FALSE(got.rows.empty());
  std::vector<std::string> recorded;
  for (const auto& r : got.rows) recorded.push_back(r[*got.column("t_s")]);
  const std::string last = recorded.back();
  std::size_t expected = 0;
  for (const auto& r : sent.rows) {
    const std::string t = r[*sent.column("t_s")];
    if (r[*sent.column("phase")] == "idle") continue;
    ++expected;
    EXPECT_NE(std::find(recorded.begin(), recorded.end(), t), recorded.end()) << "status at t_s " << t << " not recorded";
    if (t == last) break;
  }
  EXPECT_GT(expected, 10u);
  EXPECT_EQ(got.rows.back()[*got.column("phase")], "landed");
}

}  // namespace
}  // namespace mcq::testing
