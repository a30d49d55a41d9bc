// The exploration job never takes the flight process down: a step that
// throws (parameters a library refuses) comes back as a result that names the
// failure and says "no reachable frontier", so the vehicle homes.
#include <gtest/gtest.h>

#include <cmath>

#include "onboard/exploration_stage.hpp"
#include "onboard/job_runner.hpp"

namespace {

using mcq::onboard::ExplorationStage;
using mcq::onboard::InlineJobRunner;

mcq::autonomy::ExplorationInput scanAt(double t_s) {
  mcq::autonomy::ExplorationInput in;
  in.t_s = t_s;
  for (int i = 0; i < 50; ++i)  // a few returns from a wall 4 m ahead
    in.points_W.emplace_back(4.0f, -1.0f + 0.04f * static_cast<float>(i), 0.0f);
  return in;
}

TEST(ExplorationStage, AStepThatThrowsBecomesAFailedResultNotACrash) {
  InlineJobRunner runner;
  ExplorationStage stage(mcq::autonomy::ExplorationPipelineConfig{}, {}, runner);
  auto in = scanAt(1.0);
  mcq::mission::ExplorationParams bad;
  bad.fov_h_rad = 7.0;  // > 2 pi: the explorer's own check refuses it
  in.params = bad;
  stage.submit(std::move(in));
  ASSERT_FALSE(stage.due(1.05, true).has_value());  // not before its time
  const auto out = stage.due(1.1, true);
  ASSERT_TRUE(out.has_value());
  EXPECT_FALSE(out->error.empty());
  EXPECT_NE(out->error.find("fov"), std::string::npos) << out->error;
  EXPECT_TRUE(out->no_reachable_frontier);
  EXPECT_TRUE(out->path_W.empty());
  EXPECT_DOUBLE_EQ(out->t_s, 1.0);
}

TEST(ExplorationStage, AGoodStepHasNoError) {
  InlineJobRunner runner;
  ExplorationStage stage(mcq::autonomy::ExplorationPipelineConfig{}, {}, runner);
  stage.submit(scanAt(2.0));
  const auto out = stage.due(2.1, true);
  ASSERT_TRUE(out.has_value());
  EXPECT_TRUE(out->error.empty()) << out->error;
  EXPECT_GT(out->explored_volume_m3, 0.0);
}

}  // namespace
