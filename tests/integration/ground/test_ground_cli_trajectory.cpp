// mcq_ground with trajectory plans written in YAML (docs/ground-station.md
// "Trajectory plans"): validate names the field and line of a bad piece,
// upload delivers the expanded points (with headings and a CSV file read from
// beside the plan) over real Fast DDS to a fake flight stack that answers
// with a real mission::MissionSupervisor (the flight's own validation).
#include <gtest/gtest.h>

#include "cli_harness.hpp"
#include "fake_flight.hpp"
#include "plan/plan_yaml.hpp"

namespace mcq::testing {
namespace {

const std::string kPlan =
    "plan_id: traj-cli\n"
    "version: 2\n"
    "time_budget_s: 120\n"
    "max_speed_m_s: 1.0\n"
    "trajectory:\n"
    "  - hover: {duration_s: 5}\n"
    "  - step: {by_m: [2, 0, 0], hold_s: 8, yaw_deg: 90}\n"
    "  - figure_eight: {amplitude_x_m: 2, amplitude_y_m: 1, period_s: 25}\n"
    "  - csv: legs/back.csv\n";
const std::string kCsv = "t_s,x_m,y_m,z_m,yaw_deg\n0,2,0,0,90\n5,0,0,0,0\n";

class GroundCliTrajectory : public CliTest {
 protected:
  std::string writeFiles(const std::string& plan) {
    std::filesystem::create_directories(path("legs"));
    std::ofstream(path("legs/back.csv")) << kCsv;
    return writeFilesKeepCsv(plan);
  }
  std::string writeFilesKeepCsv(const std::string& plan) {
    const std::string file = path("plan.yaml");
    std::ofstream(file) << plan;
    return file;
  }
};

TEST_F(GroundCliTrajectory, ValidateAcceptsAndNamesEveryBadPiece) {
  const auto ok = run({"validate", writeFiles(kPlan)});
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("OK"), std::string::npos) << ok.output;
  // Too fast a figure-eight (line 8) and a CSV row faster than the limit (line 2 of the file).
  std::string bad = kPlan;
  bad.replace(bad.find("period_s: 25"), 12, "period_s: 5");
  std::ofstream(path("legs/back.csv")) << kCsv;
  const std::string file = path("plan.yaml");
  std::ofstream(file) << bad;
  const auto r = run({"validate", file});
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("trajectory[2].figure_eight.period_s (line 8)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("period_s must be at least"), std::string::npos) << r.output;
  std::ofstream(path("legs/back.csv")) << "t_s,x_m,y_m,z_m\n0,2,0,0\n1,9,0,0\n";
  const auto r2 = run({"validate", writeFilesKeepCsv(kPlan)});
  EXPECT_EQ(r2.code, 1) << r2.output;
  EXPECT_NE(r2.output.find("trajectory[3].csv (line 9)"), std::string::npos) << r2.output;
  EXPECT_NE(r2.output.find("back.csv line 3"), std::string::npos) << r2.output;
}

TEST_F(GroundCliTrajectory, UploadDeliversTheExpandedPointsAndTheFlightAccepts) {
  FakeFlightConfig cfg;
  cfg.use_supervisor = true;  // the flight's validatePlan answers
  FakeFlight flight(testDomain(), cfg);
  const std::string file = writeFiles(kPlan);
  const auto r = run({"upload", file, "--timeout", "15"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("accepted"), std::string::npos) << r.output;
  const auto got = flight.plans();
  ASSERT_FALSE(got.empty());
  const auto expected = ground::loadPlanYaml(file);
  EXPECT_TRUE(mission::samePlanContent(got.back(), expected));
  const auto& tr = got.back().trajectory;
  // hover 2 + step 3 (its start repeats the hover's end with the heading) +
  // figure-eight 1 + 100 (its start, without heading, repeats the step's end)
  // + csv 2 points, times 0 .. 43 s.
  ASSERT_EQ(tr.size(), 2u + 3u + 101u + 2u);
  EXPECT_DOUBLE_EQ(tr.back().t_s, 5.0 + 8.0 + 25.0 + 5.0);
  EXPECT_TRUE(tr[2].has_yaw);  // the heading crossed DDS
  EXPECT_NEAR(tr[2].yaw_rad, M_PI / 2.0, 1e-15);
  EXPECT_FALSE(tr[5].has_yaw);
  EXPECT_TRUE(tr.back().has_yaw);
  EXPECT_DOUBLE_EQ(tr.back().yaw_rad, 0.0);
}

}  // namespace
}  // namespace mcq::testing
