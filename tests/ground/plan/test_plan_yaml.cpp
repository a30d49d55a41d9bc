#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "plan/plan_yaml.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;

const std::string kRepo = MCQ_SOURCE_DIR;

// A valid minimal plan; cases append or replace lines.
const std::string kHead = "plan_id: t\nversion: 3\n";

struct BadCase {
  const char* name;
  std::string text;
  const char* field;  // the field the error must name
  int line;           // expected 1-based line, -1: not checked
  const char* words;  // a fragment the message must contain ("" = none)
};

std::vector<Issue> issuesOf(const std::string& text) {
  try {
    parsePlanYaml(text);
  } catch (const PlanError& e) {
    return e.issues();
  }
  return {};
}

std::string dump(const std::vector<Issue>& v) { return mission::formatIssues(v); }

class MalformedPlan : public ::testing::TestWithParam<BadCase> {};

TEST_P(MalformedPlan, RejectedNamingTheField) {
  const BadCase& c = GetParam();
  const auto issues = issuesOf(c.text);
  ASSERT_FALSE(issues.empty()) << "accepted: " << c.name;
  bool found = false;
  for (const auto& i : issues) {
    if (i.field != c.field) continue;
    found = true;
    if (c.line > 0) {
      EXPECT_EQ(i.line, c.line) << dump(issues);
    }
    EXPECT_NE(i.message.find(c.words), std::string::npos) << dump(issues);
  }
  EXPECT_TRUE(found) << "field " << c.field << " not named in: " << dump(issues);
}

std::string deepNesting() {
  return kHead + "world: " + std::string(20000, '[') + std::string(20000, ']') + "\n";
}

INSTANTIATE_TEST_SUITE_P(
    Table, MalformedPlan,
    ::testing::Values(
        // wrong types
        BadCase{"speed_text", kHead + "max_speed_m_s: fast\n", "max_speed_m_s", 3, "'fast'"},
        BadCase{"speed_list", kHead + "max_speed_m_s: [1]\n", "max_speed_m_s", 3, "list"},
        BadCase{"version_float", "plan_id: t\nversion: 1.5\n", "version", 2, "integer"},
        BadCase{"version_negative", "plan_id: t\nversion: -1\n", "version", 2, "[0, 4294967295]"},
        BadCase{"version_missing", "plan_id: t\n", "version", -1, "required"},
        BadCase{"id_missing", "version: 1\n", "plan_id", -1, "required"},
        BadCase{"id_list", "plan_id: [a, b]\nversion: 1\n", "plan_id", 1, "text"},
        BadCase{"id_empty", "plan_id: ''\nversion: 1\n", "plan_id", 1, "empty"},
        BadCase{"n_float", kHead + "exploration:\n  n_neighbours: 8.5\n",
                "exploration.n_neighbours", 4, "integer"},
        BadCase{"home_at_start_maybe", kHead + "home_at_start: maybe\n", "home_at_start", 3,
                "true or false"},
        BadCase{"home_two_elems", kHead + "home_W: [1, 2]\n", "home_W", 3, "2 elements"},
        BadCase{"home_text_elem", kHead + "home_W: [1, a, 2]\n", "home_W", 3, "element 1"},
        BadCase{"geofence_scalar", kHead + "geofence: 5\n", "geofence", 3, "mapping"},
        BadCase{"exploration_list", kHead + "exploration: [1, 2]\n", "exploration", 3, "mapping"},
        // out of range (validatePlan, with the line of the key)
        BadCase{"budget_zero", kHead + "time_budget_s: 0\n", "time_budget_s", 3, "(0, 3600]"},
        BadCase{"budget_huge", kHead + "time_budget_s: 1e9\n", "time_budget_s", 3, "3600"},
        BadCase{"budget_nan", kHead + "time_budget_s: .nan\n", "time_budget_s", 3, "finite"},
        BadCase{"speed_over", kHead + "max_speed_m_s: 3.5\n", "max_speed_m_s", 3, "(0, 3]"},
        BadCase{"n_30", kHead + "exploration:\n  n_neighbours: 30\n", "exploration.n_neighbours",
                4, "[1, 26]"},
        BadCase{"r_negative", kHead + "exploration:\n  known_radius_m: -2\n",
                "exploration.known_radius_m", 4, ""},
        BadCase{"fov_deg_over", kHead + "exploration:\n  fov_h_deg: 400\n",
                "exploration.fov_h_rad", 4, ""},
        BadCase{"fov_deg_just_over", kHead + "exploration:\n  fov_h_deg: 360.00000003\n",
                "exploration.fov_h_rad", 4, "6.283185307"},
        BadCase{"home_absurd", kHead + "home_at_start: false\nhome_W: [1e300, 0, 0]\n", "home_W", 4, "within"},
        BadCase{"geofence_absurd",
                kHead + "geofence:\n  enabled: true\n  min_W: [-1e9, -10, -10]\n  max_W: [10, 10, 10]\n",
                "geofence.min_W", -1, "within"},
        BadCase{"fov_both", kHead + "exploration:\n  fov_h_deg: 90\n  fov_h_rad: 1.5\n",
                "exploration.fov_h_rad", -1, "not both"},
        BadCase{"weights_zero",
                kHead + "exploration:\n  w_angle: 0\n  w_height: 0\n  w_distance: 0\n",
                "exploration", 3, "all be zero"},
        BadCase{"weight_negative", kHead + "exploration:\n  w_distance: -0.1\n",
                "exploration.w_distance", 4, ""},
        BadCase{"reserve_high", kHead + "battery_reserve_frac: 0.95\n", "battery_reserve_frac", 3,
                "[0, 0.9]"},
        BadCase{"fence_inverted",
                kHead + "geofence:\n  enabled: true\n  min_W: [0, 0, 5]\n  max_W: [10, 10, 1]\n",
                "geofence", 3, "below"},
        BadCase{"home_outside_fence",
                kHead + "home_at_start: false\nhome_W: [50, 0, 0]\ngeofence:\n  enabled: true\n"
                        "  min_W: [-10, -10, -10]\n  max_W: [10, 10, 10]\n",
                "home_W", 4, "outside"},
        // unknown and duplicate keys
        BadCase{"unknown_top", kHead + "max_sped_m_s: 1\n", "max_sped_m_s", 3, "'max_sped_m_s'"},
        BadCase{"unknown_nested", kHead + "exploration:\n  n_neighbors: 8\n",
                "exploration.n_neighbors", 4, "unknown key 'n_neighbors'"},
        BadCase{"unknown_geofence", kHead + "geofence:\n  on: true\n", "geofence.on", 4,
                "unknown"},
        BadCase{"duplicate", kHead + "max_speed_m_s: 1\nmax_speed_m_s: 2\n", "max_speed_m_s", 4,
                "duplicate"},
        // not a plan at all
        BadCase{"empty", "", "file", -1, "empty"},
        BadCase{"only_comments", "# nothing here\n\n", "file", -1, "empty"},
        BadCase{"top_list", "- a\n- b\n", "file", 1, "mapping"},
        BadCase{"top_scalar", "hello", "file", 1, "mapping"},
        BadCase{"syntax", kHead + "world: [unclosed\n", "yaml", -1, "syntax"},
        BadCase{"bad_indent", "plan_id: t\n  version: 1\n x: 2\n", "yaml", -1, "syntax"},
        BadCase{"binary_nul", std::string("plan_id: t\0\x01\x02", 13), "file", 1, "binary"},
        BadCase{"binary_junk", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), "file", 1,
                "binary"},
        BadCase{"invalid_utf8", kHead + "world: \xff\xfe\x80\n", "file", 3, "UTF-8"},
        BadCase{"two_documents", "---\nplan_id: a\nversion: 1\n---\nplan_id: b\n", "file", -1,
                "documents"},
        BadCase{"deep_nesting", deepNesting(), "yaml", -1, ""}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(PlanYaml, HugeTextRefusedBeforeParsing) {
  std::string text = kHead + "# " + std::string(kMaxYamlBytes, 'x') + "\n";
  const auto issues = issuesOf(text);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "file");
  EXPECT_NE(issues[0].message.find("limit"), std::string::npos);
}

TEST(PlanYaml, HugeAndMissingFiles) {
  const fs::path dir = fs::temp_directory_path() / ("mcq_gnd_plan_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path big = dir / "big.yaml";
  {
    std::ofstream f(big);
    f << kHead;
    for (int i = 0; i < 40000; ++i) f << "# padding padding padding padding\n";  // ~1.4 MB
  }
  try {
    loadPlanYaml(big.string());
    FAIL() << "huge file accepted";
  } catch (const PlanError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].field, "file");
    EXPECT_NE(e.issues()[0].message.find("larger than"), std::string::npos);
  }
  try {
    loadPlanYaml((dir / "nope.yaml").string());
    FAIL() << "missing file accepted";
  } catch (const PlanError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].field, "file");
    EXPECT_NE(e.issues()[0].message.find("cannot open"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("nope.yaml"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(PlanYaml, ReportsAllIssuesAtOnce) {
  const auto issues =
      issuesOf("plan_id: t\nversion: x\nmax_speed_m_s: y\nbogus: 1\nexploration:\n  r: 2\n");
  ASSERT_EQ(issues.size(), 4u) << dump(issues);
  EXPECT_EQ(issues[0].field, "version");
  EXPECT_EQ(issues[1].field, "max_speed_m_s");
  EXPECT_EQ(issues[2].field, "exploration.r");
  EXPECT_EQ(issues[3].field, "bogus");
}

TEST(PlanYaml, AFullCircleOfViewIsAccepted) {
  // 360 deg is exactly 2 pi, the explorer's own upper bound: the plan flies.
  const auto issues = issuesOf(kHead + "exploration:\n  fov_h_deg: 360\n");
  EXPECT_TRUE(issues.empty()) << dump(issues);
}

TEST(PlanYaml, MinimalPlanGetsDefaults) {
  const auto p = parsePlanYaml(kHead);
  EXPECT_EQ(p.plan_id, "t");
  EXPECT_EQ(p.version, 3u);
  EXPECT_DOUBLE_EQ(p.time_budget_s, 900.0);
  EXPECT_DOUBLE_EQ(p.max_speed_m_s, 0.8);
}

TEST(PlanYaml, ExamplePlansLoad) {
  const auto d = loadPlanYaml(kRepo + "/ground/plans/default.yaml");
  EXPECT_EQ(d.plan_id, "default");
  EXPECT_DOUBLE_EQ(d.time_budget_s, 900.0);
  EXPECT_DOUBLE_EQ(d.max_speed_m_s, 0.8);
  EXPECT_NEAR(d.exploration.fov_h_rad, 90.0 * M_PI / 180.0, 1e-12);  // from fov_h_deg
  EXPECT_EQ(d.exploration.n_neighbours, 3);
  EXPECT_FALSE(d.geofence.enabled);
  const auto f = loadPlanYaml(kRepo + "/ground/plans/fast.yaml");
  EXPECT_DOUBLE_EQ(f.max_speed_m_s, 1.5);
  const auto t = loadPlanYaml(kRepo + "/ground/plans/ten-minutes.yaml");
  EXPECT_DOUBLE_EQ(t.time_budget_s, 600.0);
}

TEST(PlanYaml, RoundTripsThroughText) {
  auto p = loadPlanYaml(kRepo + "/ground/plans/default.yaml");
  p.plan_id = "needs \"quotes\": yes";
  p.home_at_start = false;
  p.home_W = {1.25, -2.5, 0.1};
  p.geofence.enabled = true;
  p.geofence.min_W = {-5, -5, -5};
  p.geofence.max_W = {5, 5, 5};
  p.exploration.w_distance = 0.1 + 0.2;  // not exactly representable in short decimal
  p.exploration.stop_and_plan = true;
  p.exploration.stop_planning_s = 3.5;
  p.exploration.stop_segment_m = 7.25;
  const auto q = parsePlanYaml(planToYaml(p));
  EXPECT_TRUE(mission::samePlanContent(p, q)) << planToYaml(p);
}

TEST(PlanYaml, ExecutionModeOfTheExploration) {
  const std::string head = "plan_id: a\nversion: 1\nexploration:\n";
  EXPECT_FALSE(parsePlanYaml(head + "  n_neighbours: 3\n").exploration.stop_and_plan) << "default: the paper's";
  const auto b = parsePlanYaml(head + "  execution: stop_and_plan\n  stop_planning_s: 1.5\n");
  EXPECT_TRUE(b.exploration.stop_and_plan);
  EXPECT_DOUBLE_EQ(b.exploration.stop_planning_s, 1.5);
  EXPECT_FALSE(parsePlanYaml(head + "  execution: plan_while_flying\n").exploration.stop_and_plan);
  try {
    parsePlanYaml(head + "  execution: sometimes\n");
    FAIL() << "accepted";
  } catch (const PlanError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("exploration.execution"), std::string::npos) << w;
    EXPECT_NE(w.find("stop_and_plan"), std::string::npos) << w;
  }
  try {
    parsePlanYaml(head + "  stop_planning_s: 90\n");
    FAIL() << "accepted";
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("exploration.stop_planning_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mcq::ground
