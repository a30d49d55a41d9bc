// Energy-aware return end to end over real DDS: in a tube far too
// long to explore on a small (15 Wh) battery, with a time budget longer than
// the battery lasts, the flight stack turns home for energy (not for time, not
// for a finished map), lands at the start, and the battery never runs out: it
// ends above the plan's reserve minus a small margin. No collision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "mission/command.hpp"
#include "mission_harness.hpp"

namespace {

// The world's start (simulator/worlds/long-tube.yaml) is home.
const Eigen::Vector3d kStart_W(4.0, 0.0, 0.0);

TEST(EnergyReturnMission, LongTubeSmallBatteryHomesForEnergyAndLands) {
  mcq::testing::MissionRunOptions o;
  o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/long-tube.yaml";
  o.sim_args = {"--vehicle", std::string(MCQ_SOURCE_DIR) + "/tests/integration/flight/small_battery_vehicle.yaml"};
  o.plan.plan_id = "energy-return";
  o.plan.version = 1;
  // 15 Wh at ~220 W hover lasts ~245 s: the budget must outlast the battery
  // so that only the energy rule can send the vehicle home.
  o.plan.time_budget_s = 900.0;
  o.plan.max_speed_m_s = 1.0;
  o.plan.battery_reserve_frac = 0.2;
  o.sim_duration_s = 1000.0;
  o.wall_limit = std::chrono::seconds(900);
  o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/energy-return";
  std::filesystem::remove_all(o.run_dir);
  const auto r = mcq::testing::runMission(o);
  ASSERT_TRUE(r.plan_accepted) << r.plan_reason;
  ASSERT_TRUE(r.start_accepted) << r.start_reason;
  ASSERT_FALSE(r.status.empty());

  // Homing started, and for energy: the supervisor's phase event carries the
  // reason ("explore -> homing: energy: 43120 J left, home needs ...").
  std::string homing;
  for (std::size_t i = 0; i < r.flight_event_codes.size() && homing.empty(); ++i)
    if (r.flight_event_codes[i] == "phase" && r.flight_event_texts[i].find("-> homing:") != std::string::npos)
      homing = r.flight_event_texts[i];
  ASSERT_FALSE(homing.empty()) << "no homing transition; phases " << ::testing::PrintToString(r.phases);
  EXPECT_NE(homing.find("-> homing: energy:"), std::string::npos) << homing;

  // Landed at the start.
  EXPECT_TRUE(r.landed) << ::testing::PrintToString(r.phases);
  const auto& last = r.status.back();
  EXPECT_EQ(static_cast<mcq::mission::Phase>(last.phase), mcq::mission::Phase::Landed)
      << ::testing::PrintToString(r.phases);
  EXPECT_LT(last.distance_from_base_m, 1.5);
  EXPECT_LT((last.p_W - kStart_W).head<2>().norm(), 1.5) << last.p_W.transpose();
  EXPECT_EQ(r.collisions(), 0u);

  // Did it go far, and did the battery hold? The state of charge never reaches
  // zero and ends above the reserve less a margin of 5 % of capacity (the
  // estimate home has a 30 % margin; the margin here covers a landing
  // that costs more than the 15 s the estimate assumes).
  double min_soc = 1.0, max_dist = 0.0, soc_at_homing = -1.0, t_homing = -1.0;
  for (const auto& s : r.status) {
    min_soc = std::min(min_soc, s.battery_soc);
    max_dist = std::max(max_dist, s.distance_from_base_m);
    if (t_homing < 0 && static_cast<mcq::mission::Phase>(s.phase) == mcq::mission::Phase::Homing) {
      t_homing = s.t_s;
      soc_at_homing = s.battery_soc;
    }
  }
  const double margin = 0.05;
  EXPECT_GT(min_soc, 0.0);
  EXPECT_GE(last.battery_soc, o.plan.battery_reserve_frac - margin);
  // It explored a fair way in before turning, and nowhere near the end (~255 m).
  EXPECT_GT(max_dist, 20.0);
  EXPECT_LT(max_dist, 200.0);
  std::printf(
      "energy return: homing at t=%.1f s, soc %.3f (%s); farthest %.1f m; landed at t=%.1f s, soc %.3f, min "
      "soc %.3f; %.0f s wall\n",
      t_homing, soc_at_homing, homing.c_str(), max_dist, last.t_s, last.battery_soc, min_soc, r.wall_s);
}

}  // namespace
