// A flight computer that restarts (docs/restart.md), on the bench: the
// onboard object writes checkpoints as it flies (at an accepted plan, at
// each phase change, every checkpoint_every_s), and a second onboard object
// restored from one goes on with the same mission: same phase, home and
// mission clock, rotors on at its first step, never a second take-off, the
// map rebuilt, the logs appended to.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "onboard_harness.hpp"

namespace fs = std::filesystem;

namespace {

using mcq::mission::Phase;
using mcq::onboard::CheckpointStore;
using mcq::onboard::InlineJobRunner;
using mcq::testing::OnboardBench;

std::size_t lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}
std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
double meanOf(const mcq::onboard::Rotors& w) {
  double s = 0.0;
  for (double x : w) s += x;
  return s / static_cast<double>(w.size());
}

class Restart : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("mcq_restart_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  mcq::onboard::OnboardConfig config(bool resume) const {
    mcq::onboard::OnboardConfig c;
    c.recorder.log_dir = dir.string();
    c.recorder.checkpoint_every_s = 1.0;
    c.recorder.resume = resume;
    return c;
  }
  fs::path dir;
};

TEST_F(Restart, CheckpointsAreWrittenAtThePlanAtPhaseChangesAndPeriodically) {
  InlineJobRunner runner;
  OnboardBench bench(runner, config(false));
  bench.takeOff();  // plan at 0, start at 0.1 (idle -> takeoff), explore by 1 s
  const CheckpointStore store(dir.string());
  const auto at_explore = store.read().checkpoint;
  EXPECT_EQ(at_explore.reason, "phase");
  EXPECT_EQ(at_explore.stack.executive.supervisor.phase, Phase::Explore);
  const std::uint64_t n_explore = bench.onboard().checkpointsWritten();
  EXPECT_EQ(n_explore, 3u) << "the plan, the start, take-off height reached";
  bench.fly(1.0, 3.5);
  const auto later = store.read().checkpoint;
  EXPECT_EQ(later.reason, "period");
  EXPECT_EQ(bench.onboard().checkpointsWritten(), n_explore + 2) << "one a second of mission time";
  EXPECT_NEAR(later.t_s, at_explore.t_s + 2.0, 0.01);
  EXPECT_TRUE(later.stack.executive.supervisor.has_plan);
  EXPECT_EQ(later.stack.executive.supervisor.plan.plan_id, "bench");
  EXPECT_NEAR(later.stack.executive.supervisor.mission_start_t_s, 0.1, 1e-9);
  EXPECT_FALSE(store.read().map_path.empty());
}

TEST_F(Restart, ARestoredFlightGoesOnExploringWithoutASecondTakeOff) {
  Eigen::Vector3d p_at_kill;
  double t_ckpt = 0.0, explored_ckpt = 0.0;
  std::size_t log_rows = 0;
  std::string events_before;
  {
    InlineJobRunner runner;
    OnboardBench first(runner, config(false));
    first.takeOff();
    first.fly(1.0, 4.2);
    const auto cp = CheckpointStore(dir.string()).read().checkpoint;
    t_ckpt = cp.t_s;
    explored_ckpt = cp.stack.executive.explored_volume_m3;
    p_at_kill = first.p_W;
    log_rows = lines(dir / "flight_log.csv");
    events_before = bytes(dir / "events.csv");
  }  // killed here: no shutdown, no summary
  ASSERT_NEAR(t_ckpt, 3.5, 0.01) << "explore at 0.5 s, then one a second";
  ASSERT_GT(explored_ckpt, 10.0);

  InlineJobRunner runner;
  OnboardBench second(runner, config(true));
  second.p_W = p_at_kill;
  second.onboard().restore(CheckpointStore(dir.string()).read());
  EXPECT_EQ(second.onboard().phase(), Phase::Explore);
  const auto cmd = second.step(4.2);
  EXPECT_GT(meanOf(cmd), 0.5 * second.hover_rad_s()) << "airborne: the rotors fly at the first step";
  ASSERT_NE(second.out.find("flight_recovered"), nullptr);
  EXPECT_NE(second.out.find("flight_recovered")->text.find("phase explore"), std::string::npos)
      << second.out.find("flight_recovered")->text;
  second.fly(4.205, 6.0);
  EXPECT_EQ(second.out.count("phase"), 0u) << "no phase change: no take-off, no landing";
  EXPECT_EQ(second.onboard().phase(), Phase::Explore);
  const auto st = second.onboard().status();
  EXPECT_NEAR(st.mission_time_s, st.t_s - 0.1, 1e-6) << "the mission clock goes on from the start at 0.1 s";
  EXPECT_GE(st.explored_volume_m3, explored_ckpt) << "the map was rebuilt, not started afresh";
  // The logs of the first process are there, the second's rows after them.
  EXPECT_GT(lines(dir / "flight_log.csv"), log_rows + 10);
  const std::string events_after = bytes(dir / "events.csv");
  EXPECT_EQ(events_after.rfind(events_before, 0), 0u) << "events.csv appended, not truncated";
  EXPECT_EQ(events_after.find("t_s,code,text"), events_after.rfind("t_s,code,text")) << "one header";
  EXPECT_NE(events_after.find("flight_recovered"), std::string::npos);
}

TEST_F(Restart, ARestartDuringTheTakeOffClimbsToTheSameHeightNotASecondOne) {
  Eigen::Vector3d p_at_kill;
  {
    InlineJobRunner runner;
    OnboardBench first(runner, config(false));
    mcq::mission::MissionPlan plan;
    plan.plan_id = "bench";
    ASSERT_TRUE(first.onboard().offerPlan(plan, 0.0).accepted);
    first.fly(0.0, 0.1);
    ASSERT_TRUE(first.onboard().command(mcq::mission::CommandKind::Start, "test", 0.1).accepted);
    first.fly(0.1, 0.5);  // the start's checkpoint is the newest
    ASSERT_EQ(first.onboard().phase(), Phase::TakeOff);
    p_at_kill = first.p_W + Eigen::Vector3d(0, 0, 0.7);  // half-way up
  }
  InlineJobRunner runner;
  OnboardBench second(runner, config(true));
  second.p_W = p_at_kill;
  second.onboard().restore(CheckpointStore(dir.string()).read());
  second.fly(0.5, 0.6);
  EXPECT_EQ(second.onboard().phase(), Phase::TakeOff);
  EXPECT_NEAR(second.onboard().status().p_ref_W.z(), 1.5, 1e-9)
      << "the take-off point of the first process plus the take-off height, not 0.7 m above it";
  second.p_W.z() = 1.5;
  second.fly(0.6, 1.0);
  EXPECT_EQ(second.onboard().phase(), Phase::Explore);
  ASSERT_EQ(second.out.count("phase"), 1u);
  EXPECT_EQ(second.out.find("phase")->text.rfind("takeoff -> explore", 0), 0u) << second.out.find("phase")->text;
}

TEST_F(Restart, NoCheckpointsWithoutARecorderOrWithThePeriodZero) {
  InlineJobRunner runner;
  mcq::onboard::OnboardConfig c = config(false);
  c.recorder.checkpoint_every_s = 0.0;
  OnboardBench bench(runner, c);
  bench.takeOff();
  bench.fly(1.0, 2.0);
  EXPECT_EQ(bench.onboard().checkpointsWritten(), 0u);
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));
  mcq::onboard::FlightRecorderConfig bad;
  bad.checkpoint_every_s = -1.0;
  EXPECT_THROW(mcq::onboard::validate(bad), std::invalid_argument);
}

}  // namespace
