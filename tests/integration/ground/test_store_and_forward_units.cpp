// Store and forward on the ground, without DDS: the resequencer (order,
// duplicates, gaps, what the store no longer holds, giving up), CSV files
// appended to and never truncated, and a record sink restarted on a run
// directory that writes each row exactly once, the same rows an unbroken
// sink writes.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "app/record_sink.hpp"
#include "app/resequencer.hpp"
#include "report/csv_reader.hpp"
#include "report/csv_recorder.hpp"

namespace mcq::ground::app {
namespace {

namespace fs = std::filesystem;
using mission::Phase;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcq_sf_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  fs::path dir_;
};

TEST(Resequencer, HandsOnInOrderOnceAndFindsTheGap) {
  Resequencer<int> r;
  std::vector<int> out;
  const auto take = [&] { r.drain([&](int v) { out.push_back(v); }); };
  EXPECT_TRUE(r.add(1, 10));
  EXPECT_TRUE(r.add(2, 20));
  take();
  EXPECT_EQ(out, (std::vector<int>{10, 20}));
  EXPECT_FALSE(r.add(2, 99));  // already handed on
  EXPECT_FALSE(r.add(0, 99));  // not numbered
  EXPECT_TRUE(r.add(5, 50));
  EXPECT_FALSE(r.add(5, 51));  // buffered already
  take();
  EXPECT_EQ(out.size(), 2u);  // 3 and 4 are missing
  ASSERT_TRUE(r.gap());
  EXPECT_EQ(r.gap()->first, 3u);
  EXPECT_EQ(r.gap()->last, 4u);
  // Asked at once, again only after retry_s.
  ASSERT_TRUE(r.toRequest(100.0));
  EXPECT_FALSE(r.toRequest(101.0));
  EXPECT_TRUE(r.toRequest(102.5));
  r.add(4, 40);
  r.add(3, 30);
  take();
  EXPECT_EQ(out, (std::vector<int>{10, 20, 30, 40, 50}));
  EXPECT_FALSE(r.gap());
  EXPECT_FALSE(r.waiting());
}

TEST(Resequencer, WhatTheStoreNoLongerHoldsIsSkippedAndAStuckGapGivenUp) {
  ResequencerConfig c;
  c.give_up_s = 10.0;
  Resequencer<int> r(c);
  std::vector<int> out;
  r.add(10, 100);
  ASSERT_TRUE(r.toRequest(0.0));
  // The store holds 6.. only: 1-5 are lost, 6-9 still to come.
  const auto lost = r.storedFrom(6);
  ASSERT_TRUE(lost);
  EXPECT_EQ(lost->first, 1u);
  EXPECT_EQ(lost->last, 5u);
  EXPECT_EQ(r.gap()->first, 6u);
  r.toRequest(1.0);
  EXPECT_FALSE(r.giveUp(5.0));
  const auto given = r.giveUp(11.5);
  ASSERT_TRUE(given);
  EXPECT_EQ(given->first, 6u);
  EXPECT_EQ(given->last, 9u);
  r.drain([&](int v) { out.push_back(v); });
  EXPECT_EQ(out, (std::vector<int>{100}));
}

TEST_F(TempDir, CsvAppendKeepsTheRowsCountsThemAndRefusesAnotherHeader) {
  const std::string p = path("a.csv");
  {
    CsvRecorder w(p, {"t_s", "text"});
    w.append(std::vector<std::string>{"1", "one"});
    w.append(std::vector<std::string>{"2", "two, \"quoted\"\nline"});
  }
  {
    auto w = CsvRecorder::appendTo(p, {"t_s", "text"});
    EXPECT_EQ(w.rows(), 2u);
    w.append(std::vector<std::string>{"3", "three"});
  }
  const auto t = readCsvFile(p);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[1][1], "two, \"quoted\"\nline");
  EXPECT_EQ(t.rows[2][0], "3");
  EXPECT_THROW(CsvRecorder::appendTo(p, {"t_s", "other"}), CsvError);
  EXPECT_EQ(readCsvFile(p).rows.size(), 3u);  // refused: nothing truncated
  // A missing file is created with its header; a row cut short is ended.
  auto fresh = CsvRecorder::appendTo(path("new.csv"), {"x"});
  EXPECT_EQ(fresh.rows(), 0u);
  std::ofstream(path("cut.csv")) << "x\n1\n2";
  auto cut = CsvRecorder::appendTo(path("cut.csv"), {"x"});
  EXPECT_EQ(cut.rows(), 2u);
  cut.append(std::vector<double>{3.0});
  EXPECT_EQ(slurp(path("cut.csv")), "x\n1\n2\n3\n");
}

StatusSample status(std::uint32_t seq, double t, Phase phase, double vx) {
  StatusSample s;
  s.seq = seq;
  s.t_s = t;
  s.phase = phase;
  s.plan_id = "p";
  s.mission_time_s = t;
  s.battery_soc = 0.9;
  s.v_W = {vx, 0.0, 0.0};
  s.p_W = {vx * t, 0.0, 1.0};
  return s;
}
EventSample event(std::uint32_t seq, double t, const char* source, const std::string& code) {
  return {t, seq, source, "info", code, code + " text, with a comma"};
}

TEST_F(TempDir, ARestartedSinkWritesEachRowOnceAndTheSameRowsAsAnUnbrokenOne) {
  std::vector<StatusSample> st;
  for (std::uint32_t k = 1; k <= 12; ++k)
    st.push_back(status(k, 0.5 * k, k < 3 ? Phase::Idle : Phase::Explore, 0.1 * (k % 4)));
  std::vector<EventSample> ev;
  for (std::uint32_t k = 1; k <= 6; ++k) ev.push_back(event(k, k, "flight", "e" + std::to_string(k)));
  const auto sim = event(1, 2.5, "sim", "contact");
  const BatterySample b1{1.0, 0.95, 10, 1000, 50}, b2{2.0, 0.94, 20, 1000, 50};

  fs::create_directories(path("whole"));
  {
    RecordSink whole(path("whole"));
    for (const auto& s : st) whole.onStatus(s);
    for (const auto& e : ev) whole.onEvent(e);
    whole.onEvent(sim);
    whole.onBattery(b1);
    whole.onBattery(b2);
  }
  // Killed after 7 statuses, 3 events, the sim event and a battery sample;
  // restarted: the flight's store gives statuses and events from seq 1, the
  // transient-local topics give the sim event and the battery sample again.
  fs::create_directories(path("broken"));
  {
    RecordSink first(path("broken"));
    for (std::size_t k = 0; k < 7; ++k) first.onStatus(st[k]);
    for (std::size_t k = 0; k < 3; ++k) first.onEvent(ev[k]);
    first.onEvent(sim);
    first.onBattery(b1);
  }
  const std::string before = slurp(path("broken/telemetry.csv"));
  {
    RecordSink again(path("broken"), true);
    for (const auto& s : st) again.onStatus(s);
    again.onEvent(sim);
    for (const auto& e : ev) again.onEvent(e);
    again.onBattery(b1);
    again.onBattery(b2);
    EXPECT_TRUE(again.missionEnded() == false);
  }
  const std::string after = slurp(path("broken/telemetry.csv"));
  EXPECT_EQ(after.compare(0, before.size(), before), 0) << "the file was not appended to";
  EXPECT_EQ(after, slurp(path("whole/telemetry.csv")));
  EXPECT_EQ(slurp(path("broken/battery.csv")), slurp(path("whole/battery.csv")));
  // Events: every flight event once, in seq order; the sim event once.
  const auto e = readCsvFile(path("broken/events.csv"));
  std::vector<std::string> flight_codes;
  std::size_t sims = 0;
  for (const auto& r : e.rows) {
    if (r[1] == "flight") flight_codes.push_back(r[3]);
    if (r[1] == "sim") ++sims;
  }
  EXPECT_EQ(flight_codes, (std::vector<std::string>{"e1", "e2", "e3", "e4", "e5", "e6"}));
  EXPECT_EQ(sims, 1u);
}

}  // namespace
}  // namespace mcq::ground::app
