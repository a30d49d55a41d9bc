// The live view's channels (ground/foxglove/view_channels.hpp) against what
// users read: the channel table of docs/foxglove.md and the layout file
// docs/foxglove-layout.json.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "foxglove/view_channels.hpp"

namespace fg = mcq::ground::foxglove;

namespace {
std::string readSource(const std::string& rel) {
  std::ifstream in(std::string(MCQ_SOURCE_DIR) + "/" + rel);
  EXPECT_TRUE(in.good()) << rel;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(FoxgloveViewChannels, IdsAreOneToNInOrderWithDistinctTopics) {
  const auto channels = fg::viewChannels();
  ASSERT_EQ(channels.size(), 10u);
  std::set<std::string> topics;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    EXPECT_EQ(channels[i].id, i + 1);
    EXPECT_EQ(channels[i].encoding, "json");
    EXPECT_EQ(channels[i].schema_encoding, "jsonschema");
    EXPECT_FALSE(channels[i].schema.empty());
    EXPECT_TRUE(topics.insert(channels[i].topic).second) << channels[i].topic;
  }
}

TEST(FoxgloveViewChannels, TheDocumentHasARowPerChannelWithItsSchema) {
  const std::string doc = readSource("docs/foxglove.md");
  for (const auto& c : fg::viewChannels())
    EXPECT_NE(doc.find("| `" + c.topic + "` | `" + c.schema_name + "` |"), std::string::npos) << c.topic;
}

TEST(FoxgloveViewChannels, TheLayoutDrawsTheViewsTopicsInItsThreeDPanel) {
  const auto layout = nlohmann::json::parse(readSource("docs/foxglove-layout.json"));
  const auto& panel = layout.at("configById").at("3D!mcq");
  std::set<std::string> view_topics;
  for (const auto& c : fg::viewChannels()) view_topics.insert(c.topic);
  std::set<std::string> drawn;
  for (auto it = panel.at("topics").begin(); it != panel.at("topics").end(); ++it) {
    EXPECT_TRUE(view_topics.count(it.key())) << it.key() << " is not a channel of the view";
    drawn.insert(it.key());
  }
  // Everything but the transform (the panel's frames) and the status (its own panels) is drawn.
  for (const auto& t : view_topics) {
    if (t == "/mcq/tf" || t == "/mcq/status") continue;
    EXPECT_TRUE(drawn.count(t)) << t << " not in the 3D panel";
  }
  EXPECT_EQ(panel.at("followTf"), "body");
  EXPECT_EQ(layout.at("configById").at("RawMessages!status").at("topicPath"), "/mcq/status");
}
