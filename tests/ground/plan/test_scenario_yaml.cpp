#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "plan/scenario_yaml.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;
const std::string kRepo = MCQ_SOURCE_DIR;

class ScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mcq_gnd_scn_" + std::to_string(::getpid()));
    fs::create_directories(dir / "sub");
    write(dir / "sub" / "w.yaml", "x: 1\n");
    write(dir / "p.yaml", "plan_id: a\nversion: 1\n");
  }
  void TearDown() override { fs::remove_all(dir); }
  static void write(const fs::path& p, const std::string& text) {
    std::ofstream(p) << text;
  }
  fs::path dir;
};

TEST_F(ScenarioTest, ResolvesAgainstScenarioFolderThenRepoRoot) {
  // scenario in dir/sub: world next to it, plan in the "repo root" dir.
  write(dir / "sub" / "s.yaml",
        "name: s\nworld: w.yaml\nplan: p.yaml\nseed: 42\nlockstep: false\n"
        "wall_time_limit_s: 60\nsim_time_limit_s: 30\n");
  ScenarioLoadOptions o;
  o.repo_root = dir.string();
  const Scenario s = loadScenarioYaml((dir / "sub" / "s.yaml").string(), o);
  EXPECT_EQ(s.name, "s");
  EXPECT_EQ(fs::path(s.world), (dir / "sub" / "w.yaml").lexically_normal());
  EXPECT_EQ(fs::path(s.plan), (dir / "p.yaml").lexically_normal());
  EXPECT_EQ(s.seed, 42u);
  EXPECT_FALSE(s.lockstep);
  EXPECT_DOUBLE_EQ(s.wall_time_limit_s, 60.0);
  EXPECT_DOUBLE_EQ(s.sim_time_limit_s, 30.0);
  EXPECT_EQ(loadScenarioPlan(s).plan_id, "a");
}

TEST_F(ScenarioTest, FlightConfigIsOptionalAndResolvedLikeThePlan) {
  write(dir / "tuning.yaml", "planner:\n  forward_budget: 0\n");
  write(dir / "sub" / "s.yaml", "name: s\nworld: w.yaml\nplan: p.yaml\nflight_config: tuning.yaml\n");
  write(dir / "sub" / "t.yaml", "name: t\nworld: w.yaml\nplan: p.yaml\n");
  ScenarioLoadOptions o;
  o.repo_root = dir.string();
  EXPECT_EQ(fs::path(loadScenarioYaml((dir / "sub" / "s.yaml").string(), o).flight_config),
            (dir / "tuning.yaml").lexically_normal());
  EXPECT_EQ(loadScenarioYaml((dir / "sub" / "t.yaml").string(), o).flight_config, "") << "defaults";
  write(dir / "sub" / "u.yaml", "name: u\nworld: w.yaml\nplan: p.yaml\nflight_config: none.yaml\n");
  try {
    loadScenarioYaml((dir / "sub" / "u.yaml").string(), o);
    FAIL() << "a missing flight_config was accepted";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].field, "flight_config");
    EXPECT_EQ(e.issues()[0].line, 4);
  }
}

// vehicle: a vehicle file checked at load with the simulator's own parser;
// its errors name the scenario's field and line and the vehicle file's line.
TEST_F(ScenarioTest, VehicleFileIsResolvedAndCheckedAtLoad) {
  write(dir / "big-battery.yaml", "battery:\n  capacity_Wh: 120\n");
  write(dir / "sub" / "s.yaml", "name: s\nworld: w.yaml\nplan: p.yaml\nvehicle: big-battery.yaml\n"
                                "map_snapshot_every_s: 30\n");
  ScenarioLoadOptions o;
  o.repo_root = dir.string();
  const Scenario s = loadScenarioYaml((dir / "sub" / "s.yaml").string(), o);
  EXPECT_EQ(fs::path(s.vehicle), (dir / "big-battery.yaml").lexically_normal());
  EXPECT_DOUBLE_EQ(s.map_snapshot_every_s, 30.0);
  write(dir / "sub" / "t.yaml", "name: t\nworld: w.yaml\nplan: p.yaml\n");
  const Scenario t = loadScenarioYaml((dir / "sub" / "t.yaml").string(), o);
  EXPECT_EQ(t.vehicle, "") << "the baseline";
  EXPECT_DOUBLE_EQ(t.map_snapshot_every_s, 0.0) << "final map only";

  write(dir / "bad-vehicle.yaml", "mass_kg: 2.5\nbattery:\n  capacity_Wh: -3\n");
  write(dir / "sub" / "u.yaml", "name: u\nworld: w.yaml\nplan: p.yaml\nseed: 2\nvehicle: bad-vehicle.yaml\n");
  try {
    loadScenarioYaml((dir / "sub" / "u.yaml").string(), o);
    FAIL() << "a bad vehicle file was accepted";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].field, "vehicle");
    EXPECT_EQ(e.issues()[0].line, 5);
    const std::string at = (dir / "bad-vehicle.yaml").lexically_normal().string() + ":3:";
    EXPECT_NE(e.issues()[0].message.find(at), std::string::npos) << e.issues()[0].message;
    EXPECT_NE(e.issues()[0].message.find("battery.capacity_Wh"), std::string::npos) << e.issues()[0].message;
  }
  write(dir / "sub" / "v.yaml", "name: v\nworld: w.yaml\nplan: p.yaml\nvehicle: missing.yaml\n");
  EXPECT_THROW(loadScenarioYaml((dir / "sub" / "v.yaml").string(), o), ScenarioError);
  for (const char* bad : {"-1", "0.5", "1e9", "often"}) {
    write(dir / "sub" / "x.yaml", std::string("name: x\nworld: w.yaml\nplan: p.yaml\nmap_snapshot_every_s: ") + bad + "\n");
    try {
      loadScenarioYaml((dir / "sub" / "x.yaml").string(), o);
      ADD_FAILURE() << "map_snapshot_every_s " << bad << " accepted";
    } catch (const ScenarioError& e) {
      ASSERT_EQ(e.issues().size(), 1u) << e.what();
      EXPECT_EQ(e.issues()[0].field, "map_snapshot_every_s") << e.what();
      EXPECT_EQ(e.issues()[0].line, 4) << e.what();
    }
  }
}

TEST_F(ScenarioTest, MissingFileNamesFieldAndLine) {
  write(dir / "s.yaml", "name: s\nworld: nowhere.yaml\nplan: p.yaml\n");
  ScenarioLoadOptions o;
  o.repo_root = dir.string();
  try {
    loadScenarioYaml((dir / "s.yaml").string(), o);
    FAIL();
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].field, "world");
    EXPECT_EQ(e.issues()[0].line, 2);
    EXPECT_NE(e.issues()[0].message.find("not found"), std::string::npos);
  }
  o.require_files = false;
  EXPECT_NO_THROW(loadScenarioYaml((dir / "s.yaml").string(), o));
}

struct Bad {
  const char* name;
  const char* text;
  const char* field;
};

class BadScenario : public ::testing::TestWithParam<Bad> {};

TEST_P(BadScenario, Rejected) {
  ScenarioLoadOptions o;
  o.require_files = false;
  try {
    parseScenarioYaml(GetParam().text, "/tmp", o);
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    bool found = false;
    for (const auto& i : e.issues()) found = found || i.field == GetParam().field;
    EXPECT_TRUE(found) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadScenario,
    ::testing::Values(Bad{"no_name", "world: w\nplan: p\n", "name"},
                      Bad{"no_plan", "name: n\nworld: w\n", "plan"},
                      Bad{"seed_negative", "name: n\nworld: w\nplan: p\nseed: -3\n", "seed"},
                      Bad{"seed_text", "name: n\nworld: w\nplan: p\nseed: abc\n", "seed"},
                      Bad{"lockstep_num", "name: n\nworld: w\nplan: p\nlockstep: 7\n", "lockstep"},
                      Bad{"limit_zero", "name: n\nworld: w\nplan: p\nsim_time_limit_s: 0\n",
                          "sim_time_limit_s"},
                      Bad{"unknown", "name: n\nworld: w\nplan: p\nspeed: 3\n", "speed"},
                      Bad{"outage_negative", "name: n\nworld: w\nplan: p\nground_link:\n  outages:\n    - {at_s: -1, for_s: 5}\n",
                          "ground_link.outages.at_s"},
                      Bad{"outage_zero", "name: n\nworld: w\nplan: p\nground_link:\n  outages:\n    - {at_s: 1, for_s: 0}\n",
                          "ground_link.outages.for_s"},
                      Bad{"outage_unknown", "name: n\nworld: w\nplan: p\nground_link:\n  outages:\n    - {at_s: 1, for_s: 2, x: 3}\n",
                          "ground_link.outages[0].x"},
                      Bad{"delay_negative", "name: n\nworld: w\nplan: p\nground_link: {delay_s: -1}\n",
                          "ground_link.delay_s"},
                      Bad{"delay_too_long", "name: n\nworld: w\nplan: p\nground_link: {delay_s: 30.5}\n",
                          "ground_link.delay_s"},
                      Bad{"delay_text", "name: n\nworld: w\nplan: p\nground_link: {delay_s: slow}\n",
                          "ground_link.delay_s"},
                      Bad{"delay_nan", "name: n\nworld: w\nplan: p\nground_link: {delay_s: .nan}\n",
                          "ground_link.delay_s"},
                      Bad{"loss_percent", "name: n\nworld: w\nplan: p\nground_link: {loss: 5}\n",
                          "ground_link.loss"},
                      Bad{"loss_negative", "name: n\nworld: w\nplan: p\nground_link: {loss: -0.1}\n",
                          "ground_link.loss"},
                      Bad{"ground_link_unknown", "name: n\nworld: w\nplan: p\nground_link: {jitter_s: 1}\n",
                          "ground_link.jitter_s"},
                      Bad{"ground_link_empty", "name: n\nworld: w\nplan: p\nground_link: {}\n", "ground_link"},
                      Bad{"restart_negative", "name: n\nworld: w\nplan: p\nflight_restart: {at_s: -2, down_s: 1}\n",
                          "flight_restart.at_s"},
                      Bad{"restart_down_text", "name: n\nworld: w\nplan: p\nflight_restart: {at_s: 2, down_s: soon}\n",
                          "flight_restart.down_s"},
                      Bad{"restart_down_long", "name: n\nworld: w\nplan: p\nflight_restart: {at_s: 2, down_s: 601}\n",
                          "flight_restart.down_s"},
                      Bad{"restart_no_down", "name: n\nworld: w\nplan: p\nflight_restart: {at_s: 2}\n",
                          "flight_restart.down_s"},
                      Bad{"restart_unknown", "name: n\nworld: w\nplan: p\nflight_restart: {at_s: 2, down_s: 1, signal: 9}\n",
                          "flight_restart.signal"},
                      Bad{"restart_list", "name: n\nworld: w\nplan: p\nflight_restart: [1, 2]\n", "flight_restart"},
                      Bad{"restart_after_limit",
                          "name: n\nworld: w\nplan: p\nsim_time_limit_s: 60\nflight_restart: {at_s: 60, down_s: 1}\n",
                          "flight_restart.at_s"},
                      Bad{"empty", "", "file"}),
    [](const ::testing::TestParamInfo<Bad>& i) { return std::string(i.param.name); });

TEST(ScenarioGroundLink, OutagesAreRead) {
  ScenarioLoadOptions o;
  o.require_files = false;
  const Scenario s = parseScenarioYaml(
      "name: n\nworld: w\nplan: p\nground_link:\n  outages:\n    - {at_s: 12, for_s: 12}\n    - {at_s: 40.5, for_s: 3}\n",
      "/tmp", o);
  ASSERT_EQ(s.ground_link_outages.size(), 2u);
  EXPECT_DOUBLE_EQ(s.ground_link_outages[1].at_s, 40.5);
  EXPECT_DOUBLE_EQ(s.ground_link_outages[1].for_s, 3.0);
  EXPECT_TRUE(parseScenarioYaml("name: n\nworld: w\nplan: p\n", "/tmp", o).ground_link_outages.empty());
}

TEST(ScenarioGroundLink, DelayAndLossAreReadAndDefaultToNone) {
  ScenarioLoadOptions o;
  o.require_files = false;
  const Scenario s = parseScenarioYaml("name: n\nworld: w\nplan: p\nground_link: {delay_s: 5, loss: 0.05}\n", "/tmp", o);
  EXPECT_DOUBLE_EQ(s.ground_link.delay_s, 5.0);
  EXPECT_DOUBLE_EQ(s.ground_link.loss, 0.05);
  EXPECT_TRUE(s.ground_link.any());
  EXPECT_TRUE(s.ground_link_outages.empty());
  // The limits themselves are accepted; loss alone is a condition too.
  const Scenario edge = parseScenarioYaml("name: n\nworld: w\nplan: p\nground_link: {delay_s: 30, loss: 0.5}\n", "/tmp", o);
  EXPECT_DOUBLE_EQ(edge.ground_link.delay_s, 30.0);
  EXPECT_TRUE(parseScenarioYaml("name: n\nworld: w\nplan: p\nground_link: {loss: 0.01}\n", "/tmp", o).ground_link.any());
  // Outages alone, or nothing: no conditions (no namespace).
  EXPECT_FALSE(parseScenarioYaml("name: n\nworld: w\nplan: p\nground_link:\n  outages:\n    - {at_s: 1, for_s: 2}\n",
                                 "/tmp", o)
                   .ground_link.any());
  EXPECT_FALSE(parseScenarioYaml("name: n\nworld: w\nplan: p\n", "/tmp", o).ground_link.any());
}

TEST(ScenarioGroundLink, ABadDelayIsReportedWithItsLine) {
  ScenarioLoadOptions o;
  o.require_files = false;
  try {
    parseScenarioYaml("name: n\nworld: w\nplan: p\nground_link:\n  loss: 0.05\n  delay_s: 99\n", "/tmp", o, "s.yaml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].field, "ground_link.delay_s");
    EXPECT_EQ(e.issues()[0].line, 6);
    EXPECT_NE(e.issues()[0].message.find("0 to 30"), std::string::npos) << e.issues()[0].message;
  }
}

TEST(ScenarioFlightRestart, IsReadWithItsLines) {
  ScenarioLoadOptions o;
  o.require_files = false;
  const Scenario s =
      parseScenarioYaml("name: n\nworld: w\nplan: p\nflight_restart: {at_s: 14.5, down_s: 3}\n", "/tmp", o);
  ASSERT_TRUE(s.flight_restart.has_value());
  EXPECT_DOUBLE_EQ(s.flight_restart->at_s, 14.5);
  EXPECT_DOUBLE_EQ(s.flight_restart->down_s, 3.0);
  EXPECT_FALSE(parseScenarioYaml("name: n\nworld: w\nplan: p\n", "/tmp", o).flight_restart.has_value());
  try {
    parseScenarioYaml("name: n\nworld: w\nplan: p\nflight_restart:\n  at_s: 3\n  down_s: -1\n", "/tmp", o);
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].field, "flight_restart.down_s");
    EXPECT_EQ(e.issues()[0].line, 6) << "the line of the field";
  }
}

TEST(ExampleScenarios, PointAtTheRepoFiles) {
  ScenarioLoadOptions o;
  o.require_files = false;  // only the paths are checked here
  const Scenario d = loadScenarioYaml(kRepo + "/ground/scenarios/default.yaml", o);
  EXPECT_EQ(d.name, "default");
  EXPECT_EQ(fs::path(d.plan), fs::path(kRepo + "/ground/plans/default.yaml").lexically_normal());
  EXPECT_EQ(fs::path(d.world),
            fs::path(kRepo + "/simulator/worlds/lava-tube.yaml").lexically_normal());
  EXPECT_EQ(d.seed, 1u);
  EXPECT_TRUE(d.lockstep);
  EXPECT_DOUBLE_EQ(loadScenarioPlan(d).time_budget_s, 900.0);
  const Scenario t = loadScenarioYaml(kRepo + "/ground/scenarios/two-branch.yaml", o);
  EXPECT_EQ(fs::path(t.world),
            fs::path(kRepo + "/simulator/worlds/two-branch.yaml").lexically_normal());
}

// The paper's full mission: a 30-minute budget (within the plan's limits) and
// a vehicle file with the energy for it, checked at load.
TEST(ExampleScenarios, ThirtyMinutesFliesTheBiggerBattery) {
  const Scenario s = loadScenarioYaml(kRepo + "/ground/scenarios/thirty-minutes.yaml");
  EXPECT_EQ(fs::path(s.vehicle), fs::path(kRepo + "/simulator/dynamics/params/mcq-120wh.yaml").lexically_normal());
  EXPECT_DOUBLE_EQ(s.map_snapshot_every_s, 60.0);
  const auto plan = loadScenarioPlan(s);
  EXPECT_DOUBLE_EQ(plan.time_budget_s, 1800.0);
  EXPECT_TRUE(mission::validatePlan(plan).empty()) << mission::formatIssues(mission::validatePlan(plan));
  EXPECT_GT(s.sim_time_limit_s, plan.time_budget_s + 300.0) << "time to come home and land";
}

}  // namespace
}  // namespace mcq::ground
