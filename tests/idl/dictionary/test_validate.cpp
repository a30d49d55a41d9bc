#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "mission/validate.hpp"

namespace mcq::mission {
namespace {

MissionPlan goodPlan() {
  MissionPlan p;
  p.plan_id = "test";
  return p;
}

bool hasField(const std::vector<PlanIssue>& v, const std::string& f) {
  for (const auto& i : v)
    if (i.field == f) return true;
  return false;
}

TEST(ValidatePlan, DefaultsWithIdAreValid) {
  EXPECT_TRUE(validatePlan(goodPlan()).empty()) << formatIssues(validatePlan(goodPlan()));
}

struct Case {
  const char* name;
  std::function<void(MissionPlan&)> mutate;
  const char* field;  // nullptr: must stay valid
};

class ValidateTable : public ::testing::TestWithParam<Case> {};

TEST_P(ValidateTable, NamesTheField) {
  MissionPlan p = goodPlan();
  GetParam().mutate(p);
  const auto issues = validatePlan(p);
  if (GetParam().field == nullptr) {
    EXPECT_TRUE(issues.empty()) << formatIssues(issues);
  } else {
    ASSERT_FALSE(issues.empty());
    EXPECT_TRUE(hasField(issues, GetParam().field)) << formatIssues(issues);
    EXPECT_EQ(issues.size(), 1u) << formatIssues(issues);
  }
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    Ranges, ValidateTable,
    ::testing::Values(
        Case{"empty_id", [](MissionPlan& p) { p.plan_id.clear(); }, "plan_id"},
        Case{"budget_zero", [](MissionPlan& p) { p.time_budget_s = 0; }, "time_budget_s"},
        Case{"budget_max_ok", [](MissionPlan& p) { p.time_budget_s = 3600; }, nullptr},
        Case{"budget_over", [](MissionPlan& p) { p.time_budget_s = 3600.5; }, "time_budget_s"},
        Case{"budget_nan", [](MissionPlan& p) { p.time_budget_s = kNaN; }, "time_budget_s"},
        Case{"speed_zero", [](MissionPlan& p) { p.max_speed_m_s = 0; }, "max_speed_m_s"},
        Case{"speed_fast_ok", [](MissionPlan& p) { p.max_speed_m_s = 1.5; }, nullptr},
        Case{"speed_over", [](MissionPlan& p) { p.max_speed_m_s = 3.01; }, "max_speed_m_s"},
        Case{"speed_inf", [](MissionPlan& p) { p.max_speed_m_s = kInf; }, "max_speed_m_s"},
        Case{"takeoff_neg", [](MissionPlan& p) { p.takeoff_height_m = -1; }, "takeoff_height_m"},
        Case{"n_zero", [](MissionPlan& p) { p.exploration.n_neighbours = 0; },
             "exploration.n_neighbours"},
        Case{"n_26_ok", [](MissionPlan& p) { p.exploration.n_neighbours = 26; }, nullptr},
        Case{"n_27", [](MissionPlan& p) { p.exploration.n_neighbours = 27; },
             "exploration.n_neighbours"},
        Case{"r_zero", [](MissionPlan& p) { p.exploration.known_radius_m = 0; },
             "exploration.known_radius_m"},
        Case{"theta_zero", [](MissionPlan& p) { p.exploration.fov_h_rad = 0; },
             "exploration.fov_h_rad"},
        Case{"theta_2pi_ok", [](MissionPlan& p) { p.exploration.fov_h_rad = 2 * M_PI; }, nullptr},
        Case{"theta_over", [](MissionPlan& p) { p.exploration.fov_h_rad = 6.5; },
             "exploration.fov_h_rad"},
        Case{"hr_neg", [](MissionPlan& p) { p.exploration.height_band_m = -0.1; },
             "exploration.height_band_m"},
        Case{"w_neg", [](MissionPlan& p) { p.exploration.w_height = -1; },
             "exploration.w_height"},
        Case{"w_all_zero",
             [](MissionPlan& p) {
               p.exploration.w_angle = p.exploration.w_height = p.exploration.w_distance = 0;
             },
             "exploration"},
        Case{"one_weight_ok",
             [](MissionPlan& p) { p.exploration.w_angle = p.exploration.w_height = 0; }, nullptr},
        Case{"reserve_over", [](MissionPlan& p) { p.battery_reserve_frac = 0.95; },
             "battery_reserve_frac"},
        Case{"reserve_zero_ok", [](MissionPlan& p) { p.battery_reserve_frac = 0; }, nullptr},
        Case{"home_nan", [](MissionPlan& p) { p.home_W.x() = kNaN; }, "home_W"},
        Case{"fence_inverted",
             [](MissionPlan& p) {
               p.geofence.enabled = true;
               p.geofence.min_W.z() = 200;
             },
             "geofence"},
        Case{"fence_inverted_disabled_ok", [](MissionPlan& p) { p.geofence.min_W.z() = 200; },
             nullptr},
        Case{"home_outside_fence",
             [](MissionPlan& p) {
               p.geofence.enabled = true;
               p.home_at_start = false;
               p.home_W = {0, 0, 500};
             },
             "home_W"},
        Case{"fence_inf", [](MissionPlan& p) { p.geofence.max_W.y() = kInf; }, "geofence.max_W"}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(ValidatePlan, FormatIssuesIncludesLine) {
  std::vector<PlanIssue> v{{"a", "bad", 3}, {"b", "worse", -1}};
  EXPECT_EQ(formatIssues(v), "line 3: a: bad; b: worse");
}

TEST(PlanContent, EqualityDetectsAnyChange) {
  MissionPlan a = goodPlan(), b = goodPlan();
  EXPECT_TRUE(samePlanContent(a, b));
  b.exploration.w_distance += 1e-9;
  EXPECT_FALSE(samePlanContent(a, b));
  b = a;
  b.geofence.max_W.x() = 3;
  EXPECT_FALSE(samePlanContent(a, b));
}

}  // namespace
}  // namespace mcq::mission
