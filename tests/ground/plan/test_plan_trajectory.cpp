// Trajectory plans in the YAML plan format (ground/plan/trajectory_yaml.*,
// docs/ground.md "Trajectory plans"): explicit points, a CSV file of
// points next to the plan, and generated hover / step / figure-eight pieces;
// bad input names the field and the line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "mission/validate.hpp"
#include "plan/plan_yaml.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;
const std::string kRepo = MCQ_SOURCE_DIR;
const std::string kHead = "plan_id: t\nversion: 1\nmax_speed_m_s: 1.0\ntime_budget_s: 300\n";  // 4 lines

std::vector<Issue> issuesOf(const std::string& text, const std::string& base_dir = "") {
  try {
    parsePlanYaml(text, "<text>", base_dir);
  } catch (const PlanError& e) {
    return e.issues();
  }
  return {};
}

// The one issue naming field (fails if none), for line and message checks.
Issue issueNaming(const std::vector<Issue>& issues, const std::string& field) {
  for (const auto& i : issues)
    if (i.field == field) return i;
  ADD_FAILURE() << "no issue names " << field << "; got: " << mission::formatIssues(issues);
  return {};
}

// A temporary folder for plan and CSV files.
struct TempDir {
  fs::path dir = fs::temp_directory_path() / ("mcq_plan_traj_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
};

TEST(PlanTrajectory, ExplicitPointsWithHeadings) {
  const auto p = parsePlanYaml(kHead +
                               "trajectory:\n"
                               "  - points:\n"
                               "      - {t_s: 0, p_H: [0, 0, 0]}\n"
                               "      - {t_s: 4, p_H: [2, 0, 0], yaw_deg: 45}\n"
                               "      - t_s: 6\n"
                               "        p_H: [2, 1, 0]\n"
                               "        yaw_rad: 1.5\n");
  ASSERT_EQ(p.trajectory.size(), 3u);
  EXPECT_FALSE(p.trajectory[0].has_yaw);
  EXPECT_DOUBLE_EQ(p.trajectory[1].t_s, 4.0);
  EXPECT_TRUE(p.trajectory[1].p_H.isApprox(Eigen::Vector3d(2, 0, 0)));
  EXPECT_TRUE(p.trajectory[1].has_yaw);
  EXPECT_NEAR(p.trajectory[1].yaw_rad, M_PI / 4.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.trajectory[2].yaw_rad, 1.5);
}

TEST(PlanTrajectory, PiecesFollowEachOther) {
  // The manoeuvre of test_integration_control, written as pieces.
  const auto p = parsePlanYaml(kHead +
                               "trajectory:\n"
                               "  - hover: {duration_s: 10}\n"
                               "  - step: {to_m: [4, 0, 0], hold_s: 15}\n"
                               "  - figure_eight: {amplitude_x_m: 3, amplitude_y_m: 1.5, period_s: 30}\n"
                               "  - step: {by_m: [0, 0, 1], hold_s: 5, yaw_deg: 90}\n"
                               "  - points:\n"
                               "      - {t_s: 2, p_H: [4, 0, 0]}\n");
  const auto& tr = p.trajectory;
  // hover 2 points, step +2 (the start repeats the hover's end), eight 120
  // samples (the centre repeats), step +2 (its start gets the heading), points 1.
  ASSERT_EQ(tr.size(), 2u + 2u + 120u + 3u + 1u);
  EXPECT_DOUBLE_EQ(tr[0].t_s, 0.0);
  EXPECT_DOUBLE_EQ(tr[1].t_s, 10.0);
  EXPECT_TRUE(tr[1].p_H.isZero());
  EXPECT_DOUBLE_EQ(tr[2].t_s, 10.0);  // the step: same time, new offset
  EXPECT_TRUE(tr[2].p_H.isApprox(Eigen::Vector3d(4, 0, 0)));
  EXPECT_DOUBLE_EQ(tr[3].t_s, 25.0);
  // The figure-eight around the step's end: x = 3 sin(wt), y = 1.5 sin(2wt).
  const double w = 2.0 * M_PI / 30.0;
  double peak = 0.0;
  for (std::size_t k = 4; k < 4 + 120; ++k) {
    const double tau = tr[k].t_s - 25.0;
    EXPECT_NEAR(tr[k].p_H.x(), 4.0 + 3.0 * std::sin(w * tau), 1e-9) << k;
    EXPECT_NEAR(tr[k].p_H.y(), 1.5 * std::sin(2.0 * w * tau), 1e-9) << k;
    EXPECT_DOUBLE_EQ(tr[k].p_H.z(), 0.0);
    peak = std::max(peak, (tr[k].p_H - tr[k - 1].p_H).norm() / (tr[k].t_s - tr[k - 1].t_s));
  }
  EXPECT_NEAR(tr[4].t_s, 25.25, 1e-12);
  EXPECT_DOUBLE_EQ(tr[123].t_s, 55.0);
  EXPECT_TRUE(tr[123].p_H.isApprox(Eigen::Vector3d(4, 0, 0)));  // ends at the centre exactly
  EXPECT_LT(peak, 0.8886);  // analytic peak w sqrt(3^2 + 4 1.5^2) = 0.8886 m/s
  EXPECT_GT(peak, 0.88);
  // by_m from the centre, with a heading on the whole piece.
  EXPECT_TRUE(tr[124].has_yaw && tr[124].p_H.isApprox(Eigen::Vector3d(4, 0, 0)));
  EXPECT_TRUE(tr[125].p_H.isApprox(Eigen::Vector3d(4, 0, 1)));
  EXPECT_NEAR(tr[126].yaw_rad, M_PI / 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(tr[126].t_s, 60.0);
  // Points are timed from their piece's start.
  EXPECT_DOUBLE_EQ(tr[127].t_s, 62.0);
  EXPECT_FALSE(tr[127].has_yaw);
}

TEST(PlanTrajectory, CsvFileRelativeToThePlanFile) {
  TempDir d;
  d.write("legs/a.csv",
          "# comment\n"
          "\n"
          "x_m, y_m, z_m, t_s, yaw_deg\r\n"  // any column order, spaces, CRLF
          "0, 0, 0, 0, 0\n"
          "2, 0, 0, 4, 0\n"
          "2, 1, 0.5, 6, 30\n");
  const std::string plan = d.write("plan.yaml", kHead +
                                                    "trajectory:\n"
                                                    "  - hover: {duration_s: 3}\n"
                                                    "  - csv: legs/a.csv\n");
  const auto p = loadPlanYaml(plan);
  ASSERT_EQ(p.trajectory.size(), 5u);
  EXPECT_DOUBLE_EQ(p.trajectory[2].t_s, 3.0);  // the CSV's t = 0 is the hover's end
  EXPECT_DOUBLE_EQ(p.trajectory[4].t_s, 9.0);
  EXPECT_TRUE(p.trajectory[4].p_H.isApprox(Eigen::Vector3d(2, 1, 0.5)));
  EXPECT_NEAR(p.trajectory[4].yaw_rad, M_PI / 6.0, 1e-15);
  // From text, the folder is given (or the working directory).
  EXPECT_NO_THROW(parsePlanYaml(kHead + "trajectory:\n  - csv: legs/a.csv\n", "<text>", d.dir.string()));
}

TEST(PlanTrajectory, CsvErrorsNameTheFileLineAndThePlanLine) {
  TempDir d;
  d.write("bad-number.csv", "t_s,x_m,y_m,z_m\n0,0,0,0\n1,0,abc,0\n");
  d.write("bad-header.csv", "t_s,x_m,y_m,height\n0,0,0,0\n");
  d.write("no-z.csv", "t_s,x_m,y_m\n0,0,0\n");
  d.write("short-row.csv", "t_s,x_m,y_m,z_m\n0,0,0\n");
  d.write("empty.csv", "# nothing\n");
  d.write("header-only.csv", "t_s,x_m,y_m,z_m\n");
  d.write("too-fast.csv", "t_s,x_m,y_m,z_m\n0,0,0,0\n1,0.5,0,0\n2,3,0,0\n3,6,0,0\n");
  d.write("yaw-fast.csv", "t_s,x_m,y_m,z_m,yaw_deg\n0,0,0,0,0\n1,0,0,0,90\n");
  d.write("backwards.csv", "t_s,x_m,y_m,z_m\n0,0,0,0\n-1,0,0,0\n");
  struct Case {
    const char* file;
    const char* words;
  } cases[] = {
      {"bad-number.csv", "bad-number.csv line 3: column y_m: expected a finite number, got 'abc'"},
      {"bad-header.csv", "bad-header.csv line 1: unknown column 'height'"},
      {"no-z.csv", "lacks column 'z_m'"},
      {"short-row.csv", "short-row.csv line 2: expected 4 values"},
      {"empty.csv", "is empty"},
      {"header-only.csv", "no points"},
      // validatePlan's issues on the expanded points, mapped back to the row.
      {"too-fast.csv", "too-fast.csv line 4: segment from the previous point needs 2.5 m/s"},
      {"yaw-fast.csv", "yaw-fast.csv line 3 yaw_rad: heading change from the previous point needs 1.57"},
      {"backwards.csv", "backwards.csv line 3: t_s must be a time from the piece's start"},
      {"missing.csv", "cannot open"},
  };
  for (const auto& c : cases) {
    const auto issues = issuesOf(kHead + "trajectory:\n  - hover: {duration_s: 1}\n  - csv: " + c.file + "\n",
                                 d.dir.string());
    const Issue i = issueNaming(issues, "trajectory[1].csv");
    EXPECT_EQ(i.line, 7) << c.file;
    EXPECT_NE(i.message.find(c.words), std::string::npos) << c.file << ": " << i.message;
  }
  // Two rows too fast: one issue, the other counted.
  const auto issues = issuesOf(kHead + "trajectory:\n  - csv: too-fast.csv\n", d.dir.string());
  ASSERT_EQ(issues.size(), 1u) << mission::formatIssues(issues);
  EXPECT_NE(issues[0].message.find("(and 1 more such points)"), std::string::npos) << issues[0].message;
}

struct BadCase {
  const char* name;
  std::string trajectory;  // after "trajectory:" on line 5
  const char* field;
  int line;
  const char* words;
};

class BadTrajectory : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadTrajectory, RejectedNamingFieldAndLine) {
  const BadCase& c = GetParam();
  const auto issues = issuesOf(kHead + "trajectory:" + c.trajectory);
  ASSERT_FALSE(issues.empty()) << "accepted: " << c.name;
  const Issue i = issueNaming(issues, c.field);
  if (c.line > 0) EXPECT_EQ(i.line, c.line) << mission::formatIssues(issues);
  EXPECT_NE(i.message.find(c.words), std::string::npos) << mission::formatIssues(issues);
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadTrajectory,
    ::testing::Values(
        BadCase{"scalar", " 5\n", "trajectory", 5, "non-empty list of pieces"},
        BadCase{"empty_list", " []\n", "trajectory", 5, "non-empty list"},
        BadCase{"unknown_piece", "\n  - circle: {radius_m: 2}\n", "trajectory[0]", 6, "one of points:"},
        BadCase{"two_kinds", "\n  - hover: {duration_s: 1}\n    step: {to_m: [1, 0, 0], hold_s: 2}\n",
                "trajectory[0]", 6, "separate pieces"},
        BadCase{"extra_key", "\n  - hover: {duration_s: 1}\n    note: x\n", "trajectory[0].note", 7, "unknown key"},
        BadCase{"hover_missing", "\n  - hover: {}\n", "trajectory[0].hover.duration_s", -1, "required"},
        BadCase{"hover_negative", "\n  - hover:\n      duration_s: -2\n", "trajectory[0].hover.duration_s", 7,
                "(0, 3600]"},
        BadCase{"hover_text", "\n  - hover: {duration_s: long}\n", "trajectory[0].hover.duration_s", 6, "'long'"},
        BadCase{"hover_unknown", "\n  - hover: {duration: 2}\n", "trajectory[0].hover.duration", 6, "unknown key"},
        BadCase{"step_both", "\n  - step: {to_m: [1, 0, 0], by_m: [1, 0, 0], hold_s: 2}\n", "trajectory[0].step", 6,
                "one of them"},
        BadCase{"step_neither", "\n  - step: {hold_s: 2}\n", "trajectory[0].step", 6, "to_m"},
        BadCase{"step_two_elems", "\n  - step: {to_m: [1, 0], hold_s: 2}\n", "trajectory[0].step.to_m", 6,
                "2 elements"},
        BadCase{"step_far", "\n  - step: {to_m: [2000, 0, 0], hold_s: 2}\n", "trajectory[0].step", 6, "1000 m"},
        BadCase{"eight_too_fast", "\n  - figure_eight:\n      amplitude_x_m: 3\n      amplitude_y_m: 1.5\n"
                                  "      period_s: 10\n",
                "trajectory[0].figure_eight.period_s", 9, "period_s must be at least 26.65"},
        BadCase{"eight_no_amplitude", "\n  - figure_eight: {amplitude_x_m: 0, amplitude_y_m: 0, period_s: 30}\n",
                "trajectory[0].figure_eight", 6, "both be zero"},
        BadCase{"eight_negative", "\n  - figure_eight: {amplitude_x_m: -1, amplitude_y_m: 1, period_s: 30}\n",
                "trajectory[0].figure_eight.amplitude_x_m", 6, "[0, 1000]"},
        BadCase{"eight_cycles", "\n  - figure_eight: {amplitude_x_m: 1, amplitude_y_m: 1, period_s: 30, cycles: 0}\n",
                "trajectory[0].figure_eight.cycles", 6, "[1, 1000]"},
        BadCase{"eight_sample", "\n  - figure_eight: {amplitude_x_m: 1, amplitude_y_m: 1, period_s: 30, sample_s: 5}\n",
                "trajectory[0].figure_eight.sample_s", 6, "period_s / 8"},
        BadCase{"eight_missing", "\n  - figure_eight: {amplitude_x_m: 1, period_s: 30}\n",
                "trajectory[0].figure_eight.amplitude_y_m", -1, "required"},
        BadCase{"eight_too_many_points",
                "\n  - figure_eight: {amplitude_x_m: 0.1, amplitude_y_m: 0.1, period_s: 250, sample_s: 0.01}\n",
                "trajectory[0].figure_eight", 6, "above the limit of 20000"},
        BadCase{"eight_beyond_budget",
                "\n  - hover: {duration_s: 280}\n  - figure_eight: {amplitude_x_m: 1, amplitude_y_m: 1, period_s: 30}\n",
                "trajectory[1].figure_eight", 7, "t_s: must be in [0, 300]"},
        BadCase{"points_not_list", "\n  - points: 3\n", "trajectory[0].points", 6, "non-empty list"},
        BadCase{"point_scalar", "\n  - points: [5]\n", "trajectory[0].points[0]", 6, "expected a point"},
        BadCase{"point_missing_p", "\n  - points:\n      - {t_s: 0, p_H: [0, 0, 0]}\n      - {t_s: 1}\n",
                "trajectory[0].points[1].p_H", 8, "required"},
        BadCase{"point_negative_t", "\n  - points:\n      - {t_s: -1, p_H: [0, 0, 0]}\n",
                "trajectory[0].points[0].t_s", 7, ">= 0"},
        BadCase{"point_unknown", "\n  - points:\n      - {t_s: 0, p_H: [0, 0, 0], yaw: 3}\n",
                "trajectory[0].points[0].yaw", 7, "unknown key 'yaw'"},
        BadCase{"point_yaw_both", "\n  - points:\n      - {t_s: 0, p_H: [0, 0, 0], yaw_deg: 3, yaw_rad: 1}\n",
                "trajectory[0].points[0].yaw_deg", 7, "not both"},
        BadCase{"point_yaw_nan", "\n  - points:\n      - {t_s: 0, p_H: [0, 0, 0], yaw_deg: .nan}\n",
                "trajectory[0].points[0].yaw_deg", 7, "finite"},
        // validatePlan on the expanded points, with the point's own field and line
        BadCase{"point_backwards",
                "\n  - points:\n      - {t_s: 0, p_H: [0, 0, 0]}\n      - {t_s: 4, p_H: [0, 0, 0]}\n"
                "      - {t_s: 3, p_H: [0, 0, 0]}\n",
                "trajectory[0].points[2].t_s", 9, "must not be before"},
        BadCase{"point_too_fast", "\n  - points:\n      - {t_s: 0, p_H: [0, 0, 0]}\n      - {t_s: 1, p_H: [3, 0, 0]}\n",
                "trajectory[0].points[1]", 8, "needs 3 m/s, above max_speed_m_s 1"},
        BadCase{"point_yaw_fast",
                "\n  - points:\n      - {t_s: 0, p_H: [0, 0, 0], yaw_deg: 0}\n"
                "      - {t_s: 1, p_H: [0, 0, 0], yaw_deg: 60}\n",
                "trajectory[0].points[1].yaw_deg", 8, "above the yaw rate limit 0.5 rad/s"},
        BadCase{"point_far", "\n  - points:\n      - {t_s: 0, p_H: [0, 0, 1e4]}\n", "trajectory[0].points[0].p_H", 7,
                "within 1000 m"},
        BadCase{"point_beyond_budget", "\n  - points:\n      - {t_s: 400, p_H: [0, 0, 0]}\n",
                "trajectory[0].points[0].t_s", 7, "[0, 300]"},
        BadCase{"csv_not_text", "\n  - csv: [a.csv]\n", "trajectory[0].csv", 6, "text"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(PlanTrajectory, YawTurnedTheShorterWayIsWithinTheLimit) {
  // 350 deg -> 10 deg is 20 deg, not 340: 0.35 rad in 1 s passes the 0.5 rad/s limit.
  EXPECT_NO_THROW(parsePlanYaml(kHead +
                                "trajectory:\n  - points:\n      - {t_s: 0, p_H: [0, 0, 0], yaw_deg: 350}\n"
                                "      - {t_s: 1, p_H: [0, 0, 0], yaw_deg: 10}\n"));
  // A heading step (two points at one time) is flown by the yaw rate limiter.
  EXPECT_NO_THROW(parsePlanYaml(kHead +
                                "trajectory:\n  - hover: {duration_s: 2}\n  - hover: {duration_s: 5, yaw_deg: 180}\n"));
}

TEST(PlanTrajectory, RoundTripsThroughText) {
  auto p = parsePlanYaml(kHead +
                         "trajectory:\n  - hover: {duration_s: 2}\n"
                         "  - figure_eight: {amplitude_x_m: 1.1, amplitude_y_m: 0.7, period_s: 20, yaw_deg: 33}\n");
  ASSERT_GT(p.trajectory.size(), 80u);
  const auto q = parsePlanYaml(planToYaml(p));
  EXPECT_TRUE(mission::samePlanContent(p, q));
  auto r = q;
  r.trajectory[5].yaw_rad += 1e-9;  // equality sees the heading
  EXPECT_FALSE(mission::samePlanContent(p, r));
}

TEST(PlanTrajectory, ExamplePlansLoad) {
  const auto c = loadPlanYaml(kRepo + "/ground/plans/control-test.yaml");
  EXPECT_EQ(c.plan_id, "control-test");
  ASSERT_FALSE(c.trajectory.empty());
  EXPECT_DOUBLE_EQ(c.trajectory.back().t_s, 65.0);  // 10 + 15 + 30 + 10
  EXPECT_TRUE(c.trajectory.back().has_yaw);
  EXPECT_TRUE(c.trajectory.back().p_H.isApprox(Eigen::Vector3d(4, 0, 0)));
  EXPECT_TRUE(c.geofence.enabled);
  const auto s = loadPlanYaml(kRepo + "/ground/plans/survey-legs.yaml");  // with its CSV file
  ASSERT_EQ(s.trajectory.size(), 3u + 5u + 1u);
  EXPECT_DOUBLE_EQ(s.trajectory.back().t_s, 7.0 + 28.0 + 4.0);
}

}  // namespace
}  // namespace mcq::ground
