// The fault schedule file: what it accepts, and that every error names the
// field and the line.
#include <gtest/gtest.h>

#include <cmath>

#include "faults/fault_yaml.hpp"

using mcq::sim::FaultError;
using mcq::sim::FaultKind;
using mcq::sim::parseFaultsYaml;

TEST(FaultYaml, ReadsEveryKindAndIgnoresTheScenarioAroundIt) {
  const auto s = parseFaultsYaml(R"(name: a scenario
world: w.yaml
faults:
  - {kind: lidar_dropout, at_s: 30, duration_s: 3}
  - {kind: rotor_degradation, at_s: 20, rotor: 3, speed_factor: 0.9}
  - {kind: battery_cell_loss, at_s: 60, capacity_fraction: 0.25}
  - {kind: state_dropout, at_s: 15, duration_s: 1}
  - {kind: imu_failure, at_s: 40, duration_s: 0.5}
)");
  ASSERT_EQ(s.faults().size(), 5u);
  EXPECT_EQ(s.faults()[4].kind, FaultKind::ImuFailure);
  EXPECT_TRUE(s.imuFailed(40.2));
  EXPECT_FALSE(s.imuFailed(40.5)) << "0.5 s from 40 s";
  EXPECT_FALSE(s.imuFailed(39.9));
  EXPECT_EQ(s.faults()[3].kind, FaultKind::StateDropout);
  EXPECT_TRUE(s.hasStateDropout());
  EXPECT_EQ(s.faults()[0].kind, FaultKind::LidarDropout);
  EXPECT_DOUBLE_EQ(s.faults()[0].at_s, 30.0);
  EXPECT_DOUBLE_EQ(s.faults()[0].duration_s, 3.0);
  EXPECT_EQ(s.faults()[1].rotor, 3);
  EXPECT_DOUBLE_EQ(s.faults()[1].speed_factor, 0.9);
  EXPECT_TRUE(std::isinf(s.faults()[1].duration_s)) << "no duration: to the end of the run";
  EXPECT_DOUBLE_EQ(s.faults()[2].capacity_fraction, 0.25);
}

TEST(FaultYaml, NoFaultsIsAnEmptySchedule) {
  EXPECT_TRUE(parseFaultsYaml("name: x\n").empty());
  EXPECT_TRUE(parseFaultsYaml("faults: []\n").empty());
  EXPECT_TRUE(parseFaultsYaml("").empty());
}

struct BadCase {
  const char* yaml;
  const char* must_contain;
};

class FaultYamlErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(FaultYamlErrors, NameTheFieldAndTheLine) {
  try {
    parseFaultsYaml(GetParam().yaml, "f.yaml");
    FAIL() << "accepted: " << GetParam().yaml;
  } catch (const FaultError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(GetParam().must_contain), std::string::npos) << what;
    EXPECT_NE(what.find("f.yaml"), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, FaultYamlErrors,
    ::testing::Values(
        BadCase{"faults: {kind: lidar_dropout}\n", "field 'faults' must be a list"},
        BadCase{"faults:\n  - {at_s: 3}\n", "missing field 'faults[0].kind'"},
        BadCase{"faults:\n  - {kind: gremlins, at_s: 3}\n", "unknown fault 'gremlins' (known: lidar_dropout"},
        BadCase{"faults:\n  - {kind: lidar_dropout}\n", "missing field 'faults[0].at_s'"},
        BadCase{"faults:\n  - {kind: lidar_dropout, at_s: soon}\n", "'faults[0].at_s' must be a number, got 'soon'"},
        BadCase{"faults:\n  - {kind: lidar_dropout, at_s: -1}\n", "'faults[0].at_s' must be >= 0 (line 2)"},
        BadCase{"faults:\n  - {kind: lidar_dropout, at_s: .nan}\n", "must be finite"},
        BadCase{"faults:\n  - {kind: lidar_dropout, at_s: 1, duration_s: 0}\n", "'faults[0].duration_s' must be > 0"},
        BadCase{"faults:\n  - {kind: lidar_dropout, at_s: 1, rotor: 2}\n", "unknown field 'faults[0].rotor'"},
        BadCase{"faults:\n  - {kind: rotor_degradation, at_s: 1, speed_factor: 0.5}\n", "missing field 'faults[0].rotor'"},
        BadCase{"faults:\n  - {kind: rotor_degradation, at_s: 1, rotor: 9, speed_factor: 0.5}\n", "integer 1..8"},
        BadCase{"faults:\n  - {kind: rotor_degradation, at_s: 1, rotor: 2.5, speed_factor: 0.5}\n", "integer 1..8"},
        BadCase{"faults:\n  - {kind: rotor_degradation, at_s: 1, rotor: 2, speed_factor: 1.5}\n", "(0, 1]"},
        BadCase{"faults:\n  - {kind: battery_cell_loss, at_s: 1}\n", "missing field 'faults[0].capacity_fraction'"},
        BadCase{"faults:\n  - {kind: battery_cell_loss, at_s: 1, capacity_fraction: 1}\n", "(0, 1)"},
        BadCase{"faults:\n  - {kind: battery_cell_loss, at_s: 1, capacity_fraction: 0.2, duration_s: 4}\n",
                "unknown field 'faults[0].duration_s'"},
        BadCase{"faults: [\n", "not valid YAML"},
        BadCase{"- just\n- a list\n", "expected a mapping"}));

TEST(FaultYaml, MissingFileIsNamed) {
  try {
    mcq::sim::loadFaultsYaml("/nonexistent/faults.yaml");
    FAIL();
  } catch (const FaultError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/faults.yaml"), std::string::npos);
  }
}
