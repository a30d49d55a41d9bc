// Scenario files as test cases: the `faults:` list (checked with the
// simulator's parser) and the `expect:` block.
#include <gtest/gtest.h>

#include "plan/scenario_yaml.hpp"

namespace mcq::ground {
namespace {

const std::string kRepo = MCQ_SOURCE_DIR;

Scenario parse(const std::string& extra) {
  ScenarioLoadOptions o;
  o.repo_root = kRepo;
  return parseScenarioYaml("name: t\nworld: simulator/worlds/straight.yaml\nplan: ground/plans/default.yaml\n" + extra,
                           kRepo, o, "t.yaml");
}

std::string errorOf(const std::string& extra) {
  try {
    parse(extra);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioExpect, ReadsEveryCheck) {
  const auto s = parse(
      "expect:\n"
      "  outcome: landed\n"
      "  min_explored_m3: 200\n"
      "  max_collisions: 0\n"
      "  min_repositions: 1\n"
      "  max_repositions: 4\n"
      "  max_mission_time_s: 45\n"
      "  min_final_soc: 0.1\n"
      "  max_final_distance_from_base_m: 1.5\n"
      "  phases: [failsafe, homing]\n"
      "  events: [fault_start]\n"
      "  absent_events: [collision]\n"
      "  event_texts: [\"energy: \"]\n");
  const auto& x = s.expect;
  ASSERT_TRUE(x.any());
  EXPECT_EQ(*x.outcome, "landed");
  EXPECT_DOUBLE_EQ(*x.min_explored_m3, 200.0);
  EXPECT_EQ(*x.max_collisions, 0);
  EXPECT_EQ(*x.min_repositions, 1);
  EXPECT_EQ(*x.max_repositions, 4);
  EXPECT_DOUBLE_EQ(*x.max_mission_time_s, 45.0);
  EXPECT_DOUBLE_EQ(*x.min_final_soc, 0.1);
  EXPECT_DOUBLE_EQ(*x.max_final_distance_from_base_m, 1.5);
  EXPECT_EQ(x.phases, (std::vector<std::string>{"failsafe", "homing"}));
  EXPECT_EQ(x.events, (std::vector<std::string>{"fault_start"}));
  EXPECT_EQ(x.absent_events, (std::vector<std::string>{"collision"}));
  EXPECT_EQ(x.event_texts, (std::vector<std::string>{"energy: "}));
}

TEST(ScenarioExpect, NoExpectBlockIsNoVerdict) {
  const auto s = parse("");
  EXPECT_FALSE(s.expect.any());
  EXPECT_EQ(s.fault_count, 0u);
}

TEST(ScenarioExpect, ErrorsNameTheField) {
  EXPECT_NE(errorOf("expect:\n  outcome: crashed\n").find("unknown phase 'crashed'"), std::string::npos);
  EXPECT_NE(errorOf("expect:\n  phases: [explore, sleeping]\n").find("unknown phase 'sleeping'"), std::string::npos);
  EXPECT_NE(errorOf("expect:\n  min_final_soc: 2\n").find("expect.min_final_soc"), std::string::npos);
  EXPECT_NE(errorOf("expect:\n  max_collisions: -1\n").find("expect.max_collisions"), std::string::npos);
  EXPECT_NE(errorOf("expect:\n  landed: yes\n").find("unknown key 'landed'"), std::string::npos);
  EXPECT_NE(errorOf("expect:\n  events: fault_start\n").find("expected a list of texts"), std::string::npos);
  EXPECT_NE(errorOf("expect: {}\n").find("names no check"), std::string::npos);
  EXPECT_NE(errorOf("expect: yes\n").find("expect"), std::string::npos);
}

TEST(ScenarioFaults, CountedAndTheScenarioIsTheFaultFile) {
  const auto s = parse("faults:\n  - {kind: lidar_dropout, at_s: 20, duration_s: 2}\n"
                       "  - {kind: battery_cell_loss, at_s: 5, capacity_fraction: 0.5}\n");
  EXPECT_EQ(s.fault_count, 2u);
  EXPECT_EQ(s.faults_file, "t.yaml");
}

// The clock announces whether a step's state was published, so a state
// dropout is a lockstep case as well as a real-time one.
TEST(ScenarioFaults, StateDropoutInLockstepAndRealTime) {
  const std::string f = "faults:\n  - {kind: state_dropout, at_s: 20, duration_s: 1}\n";
  EXPECT_EQ(parse("lockstep: true\n" + f).fault_count, 1u);
  EXPECT_EQ(parse("lockstep: false\n" + f).fault_count, 1u);
}

TEST(ScenarioFaults, ABadFaultIsAScenarioErrorWithItsLine) {
  const std::string e = errorOf("seed: 1\nfaults:\n  - {kind: lidar_dropout, at_s: -3}\n");
  EXPECT_NE(e.find("faults"), std::string::npos) << e;
  EXPECT_NE(e.find("'faults[0].at_s' must be >= 0 (line 6)"), std::string::npos) << e;
  EXPECT_NE(errorOf("faults:\n  - {kind: meteor, at_s: 3}\n").find("unknown fault 'meteor'"), std::string::npos);
}

}  // namespace
}  // namespace mcq::ground
