#include <algorithm>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "report/status_line.hpp"

namespace mcq::ground {
namespace {

StatusView view() {
  StatusView v;
  v.phase = "explore";
  v.mission_time_s = 450.0;
  v.time_budget_s = 900.0;
  v.battery_soc = 0.784;
  v.explored_volume_m3 = 1234.4;
  v.distance_from_base_m = 56.25;
  v.goal_valid = true;
  v.goal_W = {12.34, -4.0, 1.5};
  v.goal_kind = "direct";
  return v;
}

std::string between(const std::string& s, char a, char b) {
  const auto i = s.find(a), j = s.find(b, i + 1);
  return (i == std::string::npos || j == std::string::npos) ? "" : s.substr(i + 1, j - i - 1);
}

TEST(StatusLine, ShowsEveryFieldAtWidth120) {
  const std::string s = renderStatusLine(view(), 120);
  EXPECT_EQ(s.size(), 120u);
  EXPECT_EQ(s.rfind("EXPLORE", 0), 0u) << s;
  EXPECT_NE(s.find(" 450/900 s"), std::string::npos) << s;
  EXPECT_NE(s.find("bat  78%"), std::string::npos) << s;
  EXPECT_NE(s.find("vol 1234 m3"), std::string::npos) << s;
  EXPECT_NE(s.find("base 56.2 m"), std::string::npos) << s;
  EXPECT_NE(s.find("goal direct (12.3, -4.0, 1.5)"), std::string::npos) << s;
  const std::string bar = between(s, '[', ']');
  ASSERT_FALSE(bar.empty()) << s;
  const auto filled = std::count(bar.begin(), bar.end(), '#');
  // half the budget: half the cells, to one cell of rounding
  EXPECT_LE(std::abs(2 * static_cast<int>(filled) - static_cast<int>(bar.size())), 1) << bar;
}

TEST(StatusLine, BarFollowsProgressAndClamps) {
  StatusView v = view();
  v.mission_time_s = 0.0;
  std::string bar = between(renderStatusLine(v, 140), '[', ']');
  ASSERT_EQ(bar.size(), 30u);  // capped at 30 cells
  EXPECT_EQ(std::count(bar.begin(), bar.end(), '#'), 0);
  v.mission_time_s = 1000.0;  // over budget (homing)
  bar = between(renderStatusLine(v, 140), '[', ']');
  EXPECT_EQ(std::count(bar.begin(), bar.end(), '#'), 30);
  v.mission_time_s = 300.0;
  bar = between(renderStatusLine(v, 140), '[', ']');
  EXPECT_EQ(std::count(bar.begin(), bar.end(), '#'), 10);
}

TEST(StatusLine, NarrowTerminalDropsBarAndCuts) {
  const std::string s = renderStatusLine(view(), 60);
  EXPECT_EQ(s.size(), 60u);
  EXPECT_EQ(s.find('['), std::string::npos) << s;
  EXPECT_NE(s.find("bat  78%"), std::string::npos) << s;
  EXPECT_EQ(renderStatusLine(view(), 0).size(), 1u);
}

TEST(StatusLine, NoGoalAndUnknownBattery) {
  StatusView v = view();
  v.goal_valid = false;
  v.battery_soc = NAN;
  const std::string s = renderStatusLine(v, 120);
  EXPECT_NE(s.find("goal none"), std::string::npos) << s;
  EXPECT_NE(s.find("bat --%"), std::string::npos) << s;
}

TEST(StatusLine, LinkLost) {
  StatusView v = view();
  v.link_lost = true;
  v.since_last_telemetry_s = 12.34;
  const std::string s = renderStatusLine(v, 80);
  EXPECT_EQ(s.size(), 80u);
  EXPECT_EQ(s.rfind("LINK LOST (no telemetry for 12.3 s)  last phase EXPLORE", 0), 0u) << s;
  EXPECT_EQ(s.find("bat"), std::string::npos);
}

}  // namespace
}  // namespace mcq::ground
