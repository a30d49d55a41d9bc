// The flight's tuning file: the shipped file is the compiled defaults, keys
// override, and every kind of bad input is an error that names the field and
// line and leaves the tuning as it was.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app/flight_tuning.hpp"

namespace mcq::flight {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The error's message for `text` applied to the defaults; "" when accepted.
std::string errorOf(const std::string& text, FlightTuning* out = nullptr) {
  FlightTuning t = defaultFlightTuning();
  const std::string before = flightTuningYaml(t);
  try {
    applyFlightTuningYaml(text, "t.yaml", t);
  } catch (const TuningError& e) {
    EXPECT_EQ(flightTuningYaml(t), before) << "a rejected file changed the tuning";
    return e.what();
  }
  if (out) *out = t;
  return "";
}

TEST(FlightTuning, ShippedFileIsTheCompiledDefaults) {
  const std::string path = std::string(MCQ_SOURCE_DIR) + "/flight/config/tuning.yaml";
  const std::string text = readFile(path);
  ASSERT_FALSE(text.empty()) << path;
  // The file is its header comment and then exactly what the defaults print
  // (regenerate it with `mcq_flight --print-tuning`).
  std::istringstream lines(text);
  std::string line, body;
  bool header = true;
  while (std::getline(lines, line)) {
    if (header && (line.empty() || line[0] == '#')) continue;
    header = false;
    body += line + "\n";
  }
  EXPECT_EQ(body, flightTuningYaml(defaultFlightTuning()));
  FlightTuning t = defaultFlightTuning();
  applyFlightTuningFile(path, t);
  EXPECT_EQ(flightTuningYaml(t), flightTuningYaml(defaultFlightTuning()));
}

TEST(FlightTuning, KeysOverrideAndTheRestKeepsItsValue) {
  FlightTuning t;
  ASSERT_EQ(errorOf("planner:\n  forward_budget: 0\n  cost_unknown: 8\n"
                    "nmpc:\n  state_weights: [1, 2, 3, 4, 5, 6, 7, 8]\n"
                    "mapping:\n  prob_hit: 0.8\n"
                    "apf:\n  hold_at_equilibrium: false\n",
                    &t),
            "");
  EXPECT_EQ(t.pipeline.planner.forward_budget, 0u);
  EXPECT_EQ(t.pipeline.planner.cost.cost_unknown, 8.0);
  EXPECT_EQ(t.stack.controller.nmpc.weights.state[7], 8.0);
  EXPECT_EQ(t.pipeline.mapper.prob_hit, 0.8);
  EXPECT_FALSE(t.stack.apf_hold_at_equilibrium);
  const FlightTuning d = defaultFlightTuning();
  EXPECT_EQ(t.pipeline.planner.cost.vehicle_radius_m, d.pipeline.planner.cost.vehicle_radius_m);
  EXPECT_EQ(t.pipeline.planner.max_expansions, d.pipeline.planner.max_expansions);
  EXPECT_EQ(t.stack.apf.repulsive_gain, d.stack.apf.repulsive_gain);
}

TEST(FlightTuning, PrintedTuningReadsBackToTheSameValues) {
  FlightTuning t;
  ASSERT_EQ(errorOf("apf:\n  repulsive_gain: 0.0312\n  from_sensor: true\nexplorer:\n  stall_s: 0\n  min_cluster_cells: 7\n"
                    "planner:\n  resolution_m: 0.8\n",
                    &t),
            "");
  FlightTuning back = defaultFlightTuning();
  applyFlightTuningYaml(flightTuningYaml(t), "printed", back);
  EXPECT_EQ(flightTuningYaml(back), flightTuningYaml(t));
  EXPECT_EQ(back.stack.apf.repulsive_gain, 0.0312);
  EXPECT_TRUE(back.stack.apf_from_sensor);
  EXPECT_EQ(back.pipeline.explorer.min_cluster_cells, 7u);
  EXPECT_EQ(back.pipeline.planner.cost.resolution_m, 0.8);
}

TEST(FlightTuning, EmptyFileChangesNothing) {
  FlightTuning t;
  ASSERT_EQ(errorOf("# nothing\n", &t), "");
  EXPECT_EQ(flightTuningYaml(t), flightTuningYaml(defaultFlightTuning()));
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expect;  // substring of the message
};

class BadTuning : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadTuning, RejectedNamingTheFieldAndLine) {
  const std::string msg = errorOf(GetParam().text);
  ASSERT_FALSE(msg.empty()) << "accepted: " << GetParam().text;
  EXPECT_NE(msg.find(GetParam().expect), std::string::npos) << msg;
  EXPECT_EQ(msg.rfind("t.yaml", 0), 0u) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadTuning,
    ::testing::Values(
        BadCase{"unknown_key", "planner:\n  forward_budgt: 0\n", "t.yaml:2: planner.forward_budgt: unknown key"},
        BadCase{"unknown_section", "planer:\n  forward_budget: 0\n", "t.yaml:1: planer: unknown section"},
        BadCase{"text", "mapping:\n  prob_hit: high\n", "t.yaml:2: mapping.prob_hit: expected a number, got 'high'"},
        BadCase{"nan", "apf:\n  repulsive_gain: .nan\n", "apf.repulsive_gain: "},
        BadCase{"range", "mapping:\n  prob_hit: 0.4\n", "t.yaml:2: mapping.prob_hit: 0.4 is outside [0.5, 1]"},
        BadCase{"fraction", "planner:\n  max_expansions: 1.5\n", "planner.max_expansions: expected a whole number"},
        BadCase{"negative", "planner:\n  forward_budget: -1\n", "planner.forward_budget: -1 is outside"},
        BadCase{"list_length", "nmpc:\n  input_weights: [1, 2]\n", "nmpc.input_weights: expected a list of 3"},
        BadCase{"list_item", "nmpc:\n  input_weights: [1, x, 2]\n", "nmpc.input_weights[1]: expected a number"},
        BadCase{"scalar_for_list", "nmpc:\n  state_weights: 3\n", "nmpc.state_weights: expected a list of 8"},
        BadCase{"flag_text", "apf:\n  from_sensor: 1\n", "t.yaml:2: apf.from_sensor: expected true or false, got '1'"},
        BadCase{"twice", "apf:\n  crop_m: 3\n  crop_m: 4\n", "t.yaml:3: apf.crop_m: given twice"},
        BadCase{"section_twice", "apf:\n  crop_m: 3\napf:\n  crop_m: 4\n", "t.yaml:3: apf: given twice"},
        BadCase{"not_a_map", "- 1\n- 2\n", "<root>: expected a mapping"},
        BadCase{"section_not_map", "planner: 3\n", "t.yaml:1: planner: expected a mapping"},
        BadCase{"yaml_syntax", "planner:\n  cost_unknown: [1, 2\n", "t.yaml:"},
        BadCase{"co_below_cu", "planner:\n  cost_unknown: 50\n  cost_occupied: 10\n", "planner.cost_occupied (C_o)"},
        BadCase{"resolution_ratio", "planner:\n  resolution_m: 0.3\n",
                "planner.resolution_m: 0.3 is not mapping.resolution_m (0.2) times a power of two"},
        BadCase{"thrust_bounds", "nmpc:\n  thrust_min_m_s2: 8\n  thrust_max_m_s2: 7\n", "nmpc"},
        BadCase{"library_check", "mapping:\n  prob_hit: 1\n", "t.yaml:1: mapping: mapping config: prob_hit must be in (0.5, 1)"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

TEST(FlightTuning, AWholeTuningIsCheckedAfterChangesMadeInCode) {
  FlightTuning t = defaultFlightTuning();
  EXPECT_NO_THROW(validateFlightTuning(t, "command line"));
  t.pipeline.mapper.resolution_m = 0.3;  // no longer divides the planner's 0.4 m
  try {
    validateFlightTuning(t, "command line");
    FAIL() << "accepted";
  } catch (const TuningError& e) {
    EXPECT_EQ(e.field(), "planner.resolution_m") << e.what();
  }
}

TEST(FlightTuning, MissingFileIsAnErrorNamingIt) {
  FlightTuning t = defaultFlightTuning();
  try {
    applyFlightTuningFile("/nonexistent/tuning.yaml", t);
    FAIL() << "no error";
  } catch (const TuningError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tuning.yaml: file: cannot open"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mcq::flight
