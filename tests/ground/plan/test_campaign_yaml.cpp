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
  EXPECT_NE(refusal("campaign: x\n").find("runs: is required"), std::string::npos) << refusal("campaign: x\n");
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

TEST(RunLabel, FolderSafe) {
  EXPECT_TRUE(validRunLabel("mcq-15min_seed.2"));
  for (const char* bad : {"", "..", "a/b", "a,b", "comparison", "a b"}) EXPECT_FALSE(validRunLabel(bad)) << bad;
}

}  // namespace
}  // namespace mcq::ground
