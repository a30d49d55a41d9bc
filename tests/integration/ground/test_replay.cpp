// mcq_ground replay end to end: a short straight-tube mission recorded with
// its mission.mcap, published again onto a domain of its own at 20x, and
// recorded a second time by `mcq_ground record`: the second record must be
// the first, byte for byte (telemetry, events, battery), and build its
// report. Bad files and unknown topics are refused by name.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "app/process.hpp"
#include "test_domain.hpp"
#include "test_files.hpp"

namespace mcq::testing {
namespace {

namespace fs = std::filesystem;
using ground::app::Child;
using ground::app::runToEnd;
using ground::app::SpawnSpec;

TEST(Replay, AReplayedMissionIsRecordedAgainByteForByte) {
  const fs::path dir = fs::temp_directory_path() / ("mcq_replay_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string repo = MCQ_SOURCE_DIR;
  const fs::path run = dir / "run";
  ASSERT_EQ(runToEnd({MCQ_SCENARIO_EXE,
                      {repo + "/tests/scenarios/nominal-straight.yaml", "--out", run.string(), "--quiet", "--mcap"},
                      (dir / "scenario.log").string(),
                      {}},
                     600.0),
            0)
      << readAll((dir / "scenario.log").string());
  ASSERT_TRUE(fs::is_regular_file(run / "mission.mcap"));

  const int domain = reserveTestDomain(150, 232);
  const std::string d = std::to_string(domain), keys = (run / "keys").string();
  const fs::path again = dir / "replayed";
  Child recorder = Child::spawn({MCQ_GROUND_EXE,
                                 {"--keys", keys, "--domain", d, "record", "--out", again.string(), "--until-end",
                                  "--timeout", "300", "--no-mcap"},
                                 (dir / "record.log").string(),
                                 {}});
  // --wait-for: the recorder's four topics have a matched reader before the first sample goes.
  const int rc = runToEnd({MCQ_GROUND_EXE,
                           {"--keys", keys, "--domain", d, "replay", (run / "mission.mcap").string(), "--rate", "20",
                            "--wait-for", "mcq/mission/status", "--wait-for", "mcq/flight/event", "--wait-for",
                            "mcq/sim/event", "--wait-for", "mcq/vehicle/battery"},
                           (dir / "replay.log").string(),
                           {}},
                          300.0);
  ASSERT_EQ(rc, 0) << readAll((dir / "replay.log").string());
  const std::string replay_log = readAll((dir / "replay.log").string());
  EXPECT_NE(replay_log.find("replayed "), std::string::npos) << replay_log;
  const auto rec_rc = recorder.waitFor(120.0);
  ASSERT_TRUE(rec_rc.has_value()) << "the recorder did not see the replayed mission end";
  ASSERT_EQ(*rec_rc, 0) << readAll((dir / "record.log").string());
  for (const char* f : {"telemetry.csv", "events.csv", "battery.csv"})
    EXPECT_EQ(readAll((again / f).string()), readAll((run / f).string())) << f << " differs after replay";
  EXPECT_EQ(runToEnd({MCQ_GROUND_EXE, {"report", again.string()}, (dir / "report.log").string(), {}}, 120.0), 0)
      << readAll((dir / "report.log").string());
  EXPECT_TRUE(fs::is_regular_file(again / "report.html"));

  // Not an MCAP file; a topic the file does not carry.
  EXPECT_EQ(runToEnd({MCQ_GROUND_EXE,
                      {"--no-security", "--domain", d, "replay", (run / "telemetry.csv").string()},
                      (dir / "bad.log").string(),
                      {}},
                     60.0),
            2);
  EXPECT_NE(readAll((dir / "bad.log").string()).find("is not an MCAP file"), std::string::npos)
      << readAll((dir / "bad.log").string());
  EXPECT_EQ(runToEnd({MCQ_GROUND_EXE,
                      {"--keys", keys, "--domain", d, "replay", (run / "mission.mcap").string(), "--wait-for",
                       "mcq/no/such"},
                      (dir / "topic.log").string(),
                      {}},
                     60.0),
            2);
  EXPECT_NE(readAll((dir / "topic.log").string()).find("--wait-for mcq/no/such"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mcq::testing
