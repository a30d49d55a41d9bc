// Every topic of the topology can be replayed (app/replayer.cpp's table):
// a topic added to dds/topics.hpp and the topology must be added there too.
#include <string>

#include <gtest/gtest.h>

#include "app/replayer.hpp"
#include "dds/topology.hpp"

namespace mcq::testing {
namespace {

TEST(Replay, EveryTopicOfTheTopologyCanBeReplayed) {
  for (const auto& r : dds::topology::kRoutes)
    EXPECT_TRUE(ground::app::replayable(std::string(r.topic))) << r.topic << ": add it to app/replayer.cpp";
  EXPECT_FALSE(ground::app::replayable("mcq/not/a/topic"));
}

}  // namespace
}  // namespace mcq::testing
