// The on-board store of statuses and events (onboard/downlink_store.hpp):
// numbered from 1, written row by row to status_log.csv and event_log.csv,
// and, for a restarted flight, read back from them: it holds what the
// earlier process sent, its seqs go on after the last one, and the files
// are appended to, never truncated.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "onboard/downlink_store.hpp"

namespace fs = std::filesystem;

namespace {

using mcq::onboard::DownlinkStore;
using mcq::onboard::DownlinkStoreConfig;

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

mcq::autonomy::FlightStatus status(double t) {
  mcq::autonomy::FlightStatus s;
  s.t_s = t;
  s.phase = mcq::mission::Phase::Explore;
  s.mission_time_s = t - 1.0;
  s.plan_id = "plan, with a comma";
  s.plan_version = 3;
  s.time_budget_s = 40;
  s.estimate.p_W = {t, 0.25, -1.5};
  s.estimate.v_W = {0.8, -0.01, 0.002};
  s.yaw_rad = 0.1;
  s.forward_speed_m_s = 0.79;
  s.battery.soc = 0.9 - t * 1e-3;
  s.battery.energy_used_J = 1000 * t;
  s.battery.power_W = 205.5;
  s.energy_to_home_J = 4321.0;
  s.explored_volume_m3 = 10 * t;
  s.distance_from_base_m = t;
  s.goal_valid = true;
  s.goal_kind = mcq::autonomy::GoalKind::Direct;
  s.goal_W = {t + 5, 0, -1};
  s.frontiers_direct = 4;
  s.frontiers_indirect = 9;
  s.repositions = 1;
  s.rejected_samples = 2;
  s.near_hover_frac = 0.125;
  s.reason = "take-off height reached";
  return s;
}

class Store : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("mcq_store_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  DownlinkStoreConfig config(bool resume) const {
    DownlinkStoreConfig c;
    c.log_dir = dir.string();
    c.resume = resume;
    return c;
  }
  fs::path dir;
};

TEST_F(Store, AStatusRowReadsBackAsTheGroundWouldWriteIt) {
  mcq::onboard::StoredStatus s{17, status(12.345678901234), 2};
  const std::string row = mcq::onboard::statusLogRow(s);
  mcq::onboard::StoredStatus back;
  ASSERT_TRUE(mcq::onboard::parseStatusLogRow(row, back)) << row;
  EXPECT_EQ(back.seq, 17u);
  EXPECT_EQ(back.refused_commands, 2u);
  EXPECT_EQ(back.status.plan_id, "plan, with a comma");
  EXPECT_EQ(back.status.reason, "take-off height reached");
  EXPECT_EQ(back.status.goal_kind, mcq::autonomy::GoalKind::Direct);
  EXPECT_NEAR(back.status.estimate.v_W.x(), 0.8, 1e-12);
  EXPECT_EQ(mcq::onboard::statusLogRow(back), row) << "ten significant digits, twice, are the same digits";
  EXPECT_FALSE(mcq::onboard::parseStatusLogRow(row.substr(0, row.size() / 2), back)) << "a row cut short";
}

TEST_F(Store, ARestartedStoreHoldsWhatWasSentAndGoesOnAfterIt) {
  {
    DownlinkStore first(config(false));
    for (int i = 0; i < 5; ++i) EXPECT_EQ(first.addStatus(status(1.0 + 0.5 * i), 0), static_cast<std::uint32_t>(i + 1));
    EXPECT_EQ(first.addEvent(2.5, "phase", "idle -> takeoff: start", false), 1u);
    EXPECT_EQ(first.addEvent(3.0, "sample_rejected", "imu: \"nan\", twice", true), 2u);
  }  // the process ends (killed: every row was flushed)
  const std::string status_before = bytes(dir / "status_log.csv"), events_before = bytes(dir / "event_log.csv");
  DownlinkStore second(config(true));
  EXPECT_EQ(second.firstStatusSeq(), 1u);
  EXPECT_EQ(second.lastStatusSeq(), 5u);
  EXPECT_EQ(second.lastEventSeq(), 2u);
  const auto old = second.events(2, 2, 10);
  ASSERT_EQ(old.size(), 1u);
  EXPECT_TRUE(old[0]->warning);
  EXPECT_EQ(old[0]->text, "imu: \"nan\", twice");
  EXPECT_EQ(old[0]->t_s, 3.0);
  EXPECT_EQ(second.statuses(3, 3, 10).at(0)->status.estimate.p_W.x(), 2.0);
  EXPECT_EQ(second.addStatus(status(3.5), 0), 6u) << "numbered on, not from 1";
  EXPECT_EQ(second.addEvent(3.5, "flight_recovered", "restarted", true), 3u);
  const std::string status_after = bytes(dir / "status_log.csv"), events_after = bytes(dir / "event_log.csv");
  EXPECT_EQ(status_after.rfind(status_before, 0), 0u) << "appended, not truncated";
  EXPECT_EQ(events_after.rfind(events_before, 0), 0u);
  EXPECT_EQ(status_after.find("seq,t_s"), status_after.rfind("seq,t_s")) << "one header";
}

TEST_F(Store, ARowCutShortByTheEndOfAProcessIsSkippedAndEnded) {
  {
    DownlinkStore first(config(false));
    for (int i = 0; i < 3; ++i) first.addStatus(status(1.0 + i), 0);
  }
  const std::string full = mcq::onboard::statusLogRow({4, status(4.0), 0});
  std::ofstream(dir / "status_log.csv", std::ios::app) << full.substr(0, 20);
  DownlinkStore second(config(true));
  EXPECT_EQ(second.lastStatusSeq(), 3u);
  EXPECT_EQ(second.addStatus(status(4.0), 0), 4u);
  std::ifstream in(dir / "status_log.csv");
  std::string line, last;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 6u) << "header, three rows, the cut one, the new one on a line of its own";
  EXPECT_EQ(last, full);
}

TEST_F(Store, TheCheckpointsCountersWinOverShorterLogs) {
  DownlinkStore s(config(true));  // nothing on the disk
  s.continueAfter(40, 7);
  EXPECT_EQ(s.addStatus(status(1.0), 0), 41u);
  EXPECT_EQ(s.addEvent(1.0, "x", "y", false), 8u);
  EXPECT_EQ(s.firstStatusSeq(), 41u);
}

}  // namespace
