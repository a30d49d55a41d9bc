// Campaign files: runs and baselines, every error with its field and line.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "plan/campaign_yaml.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;
const std::string kRepo = MCQ_SOURCE_DIR;

class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mcq_gnd_cmp_yaml_" + std::to_string(::getpid()));
    fs::create_directories(dir / "scn");
    fs::create_directories(dir / "export-run");
    std::ofstream(dir / "scn" / "a.yaml") << "name: a\n";
    std::ofstream(dir / "other.csv") << "t_s,x_m,y_m,z_m\n";
  }
  void TearDown() override { fs::remove_all(dir); }
  Campaign parse(const std::string& text) { return parseCampaignYaml(text, dir.string(), "c.yaml", kRepo); }
  // The issue text of a refused file.
  std::string refusal(const std::string& text) {
    try {
      parse(text);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir;
};

TEST_F(CampaignTest, RunsAndBaselinesAreResolved) {
  const auto c = parse(
      "campaign: budgets\n"
      "description: ten and fifteen minutes\n"
      "runs:\n"
      "  - label: ten-min\n"
      "    scenario: scn/a.yaml\n"
      "  - label: seed_2\n"
      "    scenario: scn/a.yaml\n"
      "    seed: 2\n"
      "    flight_config: scn/a.yaml\n"
      "baselines:\n"
      "  - label: other-planner\n"
      "    run: other.csv\n"
      "  - label: recorded\n"
      "    run: export-run\n");
  EXPECT_EQ(c.name, "budgets");
  ASSERT_EQ(c.runs.size(), 2u);
  EXPECT_EQ(c.runs[0].label, "ten-min");
  EXPECT_EQ(fs::path(c.runs[0].scenario), (dir / "scn" / "a.yaml").lexically_normal());
  EXPECT_FALSE(c.runs[0].seed);
  EXPECT_EQ(*c.runs[1].seed, 2u);
  EXPECT_EQ(c.runs[0].flight_config, "");
  EXPECT_EQ(fs::path(c.runs[1].flight_config), (dir / "scn" / "a.yaml").lexically_normal());
  ASSERT_EQ(c.baselines.size(), 2u);
  EXPECT_EQ(fs::path(c.baselines[1].run), (dir / "export-run").lexically_normal()) << "a run directory is fine";
}

TEST_F(CampaignTest, TheShippedCampaignsLoad) {
  for (const auto& e : fs::directory_iterator(kRepo + "/ground/campaigns")) {
    const auto c = loadCampaignYaml(e.path().string());
    EXPECT_FALSE(c.runs.empty()) << e.path();
  }
}

TEST_F(CampaignTest, ErrorsNameFieldAndLine) {
  EXPECT_NE(refusal("campaign: x\n").find("at least one run (runs: or matrix:)"), std::string::npos)
      << refusal("campaign: x\n");
  const std::string dup = refusal(
      "campaign: x\n"
      "runs:\n"
      "  - label: a\n"
      "    scenario: scn/a.yaml\n"
      "  - label: a\n"
      "    scenario: scn/missing.yaml\n"
      "    speed: 3\n");
  EXPECT_NE(dup.find("runs[1].label"), std::string::npos) << dup;
  EXPECT_NE(dup.find("duplicate label 'a'"), std::string::npos) << dup;
  EXPECT_NE(dup.find("runs[1].scenario"), std::string::npos) << dup;
  EXPECT_NE(dup.find("not found"), std::string::npos) << dup;
  EXPECT_NE(dup.find("unknown key 'speed'"), std::string::npos) << dup;
  EXPECT_NE(dup.find("line 7"), std::string::npos) << dup;
  const std::string bad_label = refusal("campaign: x\nruns:\n  - label: my run\n    scenario: scn/a.yaml\n");
  EXPECT_NE(bad_label.find("is not a run label"), std::string::npos) << bad_label;
  EXPECT_NE(refusal("campaign: x\nruns: [1, 2]\n").find("runs[0]: expected a mapping"), std::string::npos);
  EXPECT_NE(refusal("campaign: x\nruns: []\n").find("at least one run"), std::string::npos);
  EXPECT_NE(refusal("campaign: x\nruns:\n  - label: a\n    scenario: scn/a.yaml\n"
                    "baselines:\n  - label: b\n    run: nothing.csv\n")
                .find("baselines[0].run"),
            std::string::npos);
}

TEST_F(CampaignTest, AMatrixIsEveryCombinationWithItsConfiguration) {
  std::ofstream(dir / "w1.yaml") << "x\n";
  const auto c = parse(
      "campaign: study\n"
      "runs:\n"
      "  - label: by-hand\n"
      "    scenario: scn/a.yaml\n"
      "    time_budget_s: 300\n"
      "matrix:\n"
      "  scenario: scn/a.yaml\n"
      "  strategies: [incremental_frontier, graph_based]\n"
      "  worlds:\n"
      "    - {label: tube, world: w1.yaml}\n"
      "  seeds: [1, 2, 3]\n"
      "  budgets_s: [600, 900]\n");
  ASSERT_EQ(c.runs.size(), 1u + 2u * 1u * 3u * 2u);
  EXPECT_EQ(c.runs[0].label, "by-hand");
  EXPECT_EQ(c.runs[0].configuration, "by-hand") << "a listed run is its own configuration";
  EXPECT_DOUBLE_EQ(*c.runs[0].time_budget_s, 300.0);
  // Strategy, world, budget, then seed: a configuration's seeds side by side.
  EXPECT_EQ(c.runs[1].label, "incremental_frontier__tube__s1__600s");
  EXPECT_EQ(c.runs[2].label, "incremental_frontier__tube__s2__600s");
  EXPECT_EQ(c.runs[4].label, "incremental_frontier__tube__s1__900s");
  EXPECT_EQ(c.runs[12].label, "graph_based__tube__s3__900s");
  for (int i : {1, 2, 3}) EXPECT_EQ(c.runs[i].configuration, "incremental_frontier__tube__600s");
  EXPECT_EQ(*c.runs[3].seed, 3u);
  EXPECT_DOUBLE_EQ(*c.runs[4].time_budget_s, 900.0);
  EXPECT_EQ(c.runs[12].strategy, "graph_based");
  EXPECT_EQ(fs::path(c.runs[12].world), (dir / "w1.yaml").lexically_normal());
  EXPECT_EQ(fs::path(c.runs[12].scenario), (dir / "scn" / "a.yaml").lexically_normal());
  // Only the axes given: seeds alone.
  const auto s = parse("campaign: s\nmatrix:\n  scenario: scn/a.yaml\n  seeds: [7, 8]\n");
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.runs[0].label, "s7");
  EXPECT_EQ(s.runs[1].configuration, "run");
  EXPECT_FALSE(s.runs[1].time_budget_s);
  EXPECT_TRUE(s.runs[1].strategy.empty());
}

TEST_F(CampaignTest, MatrixErrorsNameTheField) {
  const std::string bad = refusal(
      "campaign: x\n"
      "matrix:\n"
      "  scenario: scn/a.yaml\n"
      "  strategies: [incremental_frontier, greedy]\n"
      "  seeds: [1, two, 2.5]\n"
      "  budgets_s: [0, 4000, 600]\n"
      "  worlds:\n"
      "    - {label: a__b, world: nothing.yaml}\n");
  for (const char* want : {"matrix.strategies[1]", "'greedy'", "matrix.seeds[1]", "expected an integer, got 'two'",
                           "matrix.seeds[2]", "matrix.budgets_s[0]", "matrix.budgets_s[1]", "matrix.worlds[0].label",
                           "matrix.worlds[0].world"})
    EXPECT_NE(bad.find(want), std::string::npos) << want << "\n" << bad;
  EXPECT_EQ(bad.find("matrix.budgets_s[2]"), std::string::npos) << bad;
  EXPECT_NE(refusal("campaign: x\nmatrix:\n  scenario: scn/a.yaml\n  seeds: [1, 1]\n").find("duplicate run label 's1'"),
            std::string::npos);
  EXPECT_NE(refusal("campaign: x\nmatrix:\n  seeds: [1]\n").find("matrix.scenario"), std::string::npos);
  EXPECT_NE(refusal("campaign: x\nruns:\n  - label: a\n    scenario: scn/a.yaml\n    time_budget_s: -5\n")
                .find("runs[0].time_budget_s"),
            std::string::npos);
  // 11 x 100 seeds: over the bound, refused before any run is made.
  std::string seeds;
  for (int i = 0; i < 100; ++i) seeds += (i ? ", " : "") + std::to_string(i);
  std::string budgets;
  for (int i = 1; i <= 11; ++i) budgets += (i > 1 ? ", " : "") + std::to_string(60 * i);
  EXPECT_NE(refusal("campaign: x\nmatrix:\n  scenario: scn/a.yaml\n  seeds: [" + seeds + "]\n  budgets_s: [" + budgets +
                    "]\n")
                .find("at most 1000 runs"),
            std::string::npos);
}

TEST(RunLabel, MatrixLabels) {
  EXPECT_EQ(matrixRunLabel("graph_based", "loop", 4, 900.0), "graph_based__loop__s4__900s");
  EXPECT_EQ(matrixRunLabel("", "loop", std::nullopt, 62.5), "loop__62.5s");
  EXPECT_EQ(matrixRunLabel("", "", std::nullopt, std::nullopt), "run");
}

TEST(RunLabel, FolderSafe) {
  EXPECT_TRUE(validRunLabel("mcq-15min_seed.2"));
  for (const char* bad : {"", "..", "a/b", "a,b", "comparison", "a b"}) EXPECT_FALSE(validRunLabel(bad)) << bad;
}

}  // namespace
}  // namespace mcq::ground
