// mcq_campaign end to end: three short straight-tube missions (real mcq_sim,
// mcq_flight and mcq_ground over Fast DDS: seeds 3 and 4 planning while
// flying, and the explore-stop-plan baseline) and a baseline CSV standing for
// another planner's exported run, compared in one table.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "app/campaign_runner.hpp"
#include "app/process.hpp"
#include "report/csv_reader.hpp"
#include "test_domain.hpp"
#include "test_files.hpp"

namespace mcq::testing {
namespace {

namespace fs = std::filesystem;

TEST(Campaign, FliesEveryRunAndComparesThemWithTheBaseline) {
  const fs::path dir = fs::temp_directory_path() / ("mcq_campaign_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Another planner's run, exported with the documented columns only: 0.4 m/s along x for 60 s.
  {
    std::ofstream f(dir / "other-planner.csv");
    f << "t_s,x_m,y_m,z_m,yaw_rad,explored_volume_m3\n";
    for (int i = 0; i <= 600; ++i) f << 0.1 * i << ',' << 0.04 * i << ",0,1.5,0," << 5.0 * i << "\n";
  }
  // The straight tube and short plan of tests/scenarios/nominal-straight.yaml,
  // flown as the paper does (plan while flying) and as the explore-stop-plan
  // baseline; checked here for what a campaign must carry: outcome, no collision.
  const std::string repo = MCQ_SOURCE_DIR;
  std::string plan = readAll(repo + "/tests/scenarios/plans/short-straight.yaml");
  ASSERT_EQ(plan.find("exploration:"), std::string::npos) << "the default exploration block is added here";
  plan += "exploration:\n  execution: stop_and_plan\n  stop_planning_s: 2.0\n";
  plan.replace(plan.find("plan_id: hil-short"), 18, "plan_id: hil-short-stop");
  std::ofstream(dir / "stop-and-plan.yaml") << plan;
  auto scenario = [&](const std::string& name, const std::string& plan_file) {
    const std::string path = (dir / (name + ".yaml")).string();
    std::ofstream(path) << "name: " << name << "\nworld: " << repo << "/simulator/worlds/straight.yaml\nplan: "
                        << plan_file << "\nseed: 3\nlockstep: true\nsim_time_limit_s: 120\nwall_time_limit_s: 600\n"
                        << "expect:\n  outcome: landed\n  max_collisions: 0\n  min_explored_m3: 200\n";
    return path;
  };
  const std::string flying = scenario("flying", repo + "/tests/scenarios/plans/short-straight.yaml");
  const std::string stopping = scenario("stopping", (dir / "stop-and-plan.yaml").string());
  std::ofstream(dir / "campaign.yaml") << "campaign: two-seeds\n"
                                          "runs:\n"
                                          "  - label: seed-3\n"
                                          "    scenario: " << flying << "\n"
                                          "  - label: seed-4\n"
                                          "    scenario: " << flying << "\n"
                                          "    seed: 4\n"
                                          "  - label: stop-and-plan\n"
                                          "    scenario: " << stopping << "\n"
                                          "baselines:\n"
                                          "  - label: other\n"
                                          "    run: other-planner.csv\n";
  const fs::path out = dir / "out";
  const std::string log = (dir / "campaign.log").string();
  // Two runs at a time, each on a domain of its own (the domain locks keep
  // them off every other run's and test's).
  ground::app::SpawnSpec spec{MCQ_CAMPAIGN_EXE,
                              {(dir / "campaign.yaml").string(), "--out", out.string(), "--jobs", "2"},
                              log,
                              {}};
  const int code = ground::app::runToEnd(spec, 900.0);
  const std::string text = readAll(log);
  ASSERT_EQ(code, 0) << text;
  for (const char* label : {"seed-3", "seed-4", "stop-and-plan"}) {
    EXPECT_NE(text.find(std::string("mcq_campaign: run '") + label + "' ended, exit 0"), std::string::npos) << text;
    EXPECT_TRUE(fs::exists(out / (std::string(label) + ".log"))) << label;
  }
  const auto domainOf = [&](const char* label) {
    return ground::app::summaryValue((out / label / "machine.txt").string(), "dds_domain");
  };
  EXPECT_NE(domainOf("seed-3"), domainOf("seed-4")) << "runs flown at once never share a domain";

  const std::string summary = readAll((out / "campaign.txt").string());
  EXPECT_NE(summary.find("run seed-3: exit 0, outcome landed, verdict PASS"), std::string::npos) << summary;
  EXPECT_NE(summary.find("run seed-4: exit 0, outcome landed, verdict PASS"), std::string::npos) << summary;
  EXPECT_NE(summary.find("run stop-and-plan: exit 0, outcome landed, verdict PASS"), std::string::npos) << summary;
  EXPECT_NE(readAll((out / "seed-4" / "summary.txt").string()).find("seed: 4\n"), std::string::npos);
  EXPECT_NE(readAll((out / "stop-and-plan" / "flight" / "summary.txt").string())
                .find("exploration_execution: stop_and_plan"),
            std::string::npos);

  const auto table = ground::readCsvFile((out / "comparison" / "comparison.csv").string());
  ASSERT_EQ(table.rows.size(), 4u);
  const auto label = *table.column("label"), vol = *table.column("explored_final_m3"),
             fwd = *table.column("forward_mean_m_s"), src = *table.column("source");
  EXPECT_EQ(table.rows[0][label], "seed-3");
  EXPECT_EQ(table.rows[2][label], "stop-and-plan");
  EXPECT_EQ(table.rows[3][label], "other");
  for (int r = 0; r < 2; ++r) {
    EXPECT_GT(std::stod(table.rows[r][vol]), 200.0) << "the scenario expects at least 200 m^3";
    EXPECT_GT(std::stod(table.rows[r][fwd]), 0.2) << "it explores in forward flight";
    EXPECT_NE(table.rows[r][src].find("flight_log.csv"), std::string::npos) << "the onboard record is used";
  }
  // The baseline stops at every goal: it spends a larger share of its
  // exploring time near hover than the paper's way does (the paper's claim).
  // Margin 3 points: measured 9.9 % vs 5.4 % once the direction of travel came
  // from the velocity (autonomy/direction_of_travel.hpp). The 19.9 % vs 4.8 %
  // before were inflated by that bug: at every stop the 0.1 s position
  // difference was estimate noise, V_fwd a random direction, and the baseline
  // dithered near the start (mean forward speed 0.00 m/s, 4.4 m from base).
  const auto hover = *table.column("near_hover_frac");
  EXPECT_GT(std::stod(table.rows[2][hover]), std::stod(table.rows[0][hover]) + 0.03)
      << readAll((out / "comparison" / "comparison.md").string());
  EXPECT_NEAR(std::stod(table.rows[3][vol]), 3000.0, 1e-6);
  EXPECT_NEAR(std::stod(table.rows[3][fwd]), 0.4, 1e-3);
  EXPECT_TRUE(fs::is_regular_file(out / "comparison" / "comparison.html")) << summary;

  // --resume keeps every run that has an outcome: nothing is flown again,
  // the comparison is rebuilt from the same runs.
  const auto before = fs::last_write_time(out / "seed-3" / "summary.txt");
  ground::app::SpawnSpec again{MCQ_CAMPAIGN_EXE,
                               {(dir / "campaign.yaml").string(), "--out", out.string(), "--resume"},
                               (dir / "resume.log").string(),
                               {}};
  ASSERT_EQ(ground::app::runToEnd(again, 300.0), 0) << readAll((dir / "resume.log").string());
  const std::string resumed = readAll((out / "campaign.txt").string());
  EXPECT_NE(resumed.find("run seed-3: kept, exit 0, outcome landed, verdict PASS"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("run stop-and-plan: kept, exit 0, outcome landed"), std::string::npos) << resumed;
  EXPECT_EQ(fs::last_write_time(out / "seed-3" / "summary.txt"), before);
  EXPECT_EQ(ground::readCsvFile((out / "comparison" / "comparison.csv").string()).rows.size(), 4u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mcq::testing
