// The Foxglove WebSocket protocol's messages (ground/foxglove/protocol.hpp)
// against the specification (foxglove/ws-protocol docs/spec.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "foxglove/protocol.hpp"

namespace fg = mcq::ground::foxglove;
using nlohmann::json;

TEST(FoxgloveProtocol, ServerInfoNamesTheServerWithNoCapabilities) {
  const json j = json::parse(fg::serverInfo("mcq_ground view", "42"));
  EXPECT_EQ(j["op"], "serverInfo");
  EXPECT_EQ(j["name"], "mcq_ground view");
  EXPECT_TRUE(j["capabilities"].is_array());
  EXPECT_TRUE(j["capabilities"].empty());
  EXPECT_EQ(j["sessionId"], "42");
  EXPECT_FALSE(j.contains("metadata"));
  EXPECT_EQ(json::parse(fg::serverInfo("n", "1", {{"k", "v"}}))["metadata"]["k"], "v");
}

TEST(FoxgloveProtocol, AdvertiseListsEveryChannelWithItsSchema) {
  fg::Channel a{3, "/mcq/status", "json", "mcq.MissionStatus", "{\"type\":\"object\"}", "jsonschema"};
  fg::Channel b{4, "/mcq/lidar", "json", "foxglove.PointCloud", "{}", "jsonschema"};
  const json j = json::parse(fg::advertise({a, b}));
  EXPECT_EQ(j["op"], "advertise");
  ASSERT_EQ(j["channels"].size(), 2u);
  EXPECT_EQ(j["channels"][0]["id"], 3);
  EXPECT_EQ(j["channels"][0]["topic"], "/mcq/status");
  EXPECT_EQ(j["channels"][0]["encoding"], "json");
  EXPECT_EQ(j["channels"][0]["schemaName"], "mcq.MissionStatus");
  EXPECT_EQ(j["channels"][0]["schema"], "{\"type\":\"object\"}");
  EXPECT_EQ(j["channels"][0]["schemaEncoding"], "jsonschema");
  EXPECT_EQ(j["channels"][1]["id"], 4);
  EXPECT_EQ(json::parse(fg::unadvertise({3, 4}))["channelIds"], json::array({3, 4}));
}

TEST(FoxgloveProtocol, StatusCarriesItsLevel) {
  const json j = json::parse(fg::status(fg::StatusLevel::Warning, "careful"));
  EXPECT_EQ(j["op"], "status");
  EXPECT_EQ(j["level"], 1);
  EXPECT_EQ(j["message"], "careful");
  EXPECT_EQ(json::parse(fg::status(fg::StatusLevel::Error, "x"))["level"], 2);
}

TEST(FoxgloveProtocol, MessageDataIsOpcodeSubscriptionTimestampLittleEndianThenPayload) {
  const std::string frame = fg::messageData(0x01020304u, 0x1122334455667788ull, "{\"a\":1}");
  ASSERT_EQ(frame.size(), 1u + 4u + 8u + 7u);
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(frame[i]); };
  EXPECT_EQ(byte(0), 0x01);
  EXPECT_EQ(byte(1), 0x04);
  EXPECT_EQ(byte(2), 0x03);
  EXPECT_EQ(byte(3), 0x02);
  EXPECT_EQ(byte(4), 0x01);
  const unsigned char ts[8] = {0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(byte(5 + i), ts[i]) << i;
  EXPECT_EQ(frame.substr(13), "{\"a\":1}");
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribe) {
  const auto s = fg::parseClientMessage(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":5}]})");
  EXPECT_EQ(s.op, fg::ClientMessage::Op::Subscribe);
  ASSERT_EQ(s.subscriptions.size(), 2u);
  EXPECT_EQ(s.subscriptions[0].id, 0u);
  EXPECT_EQ(s.subscriptions[0].channel_id, 3u);
  EXPECT_EQ(s.subscriptions[1].id, 7u);
  EXPECT_EQ(s.subscriptions[1].channel_id, 5u);
  const auto u = fg::parseClientMessage(R"({"op":"unsubscribe","subscriptionIds":[0,7]})");
  EXPECT_EQ(u.op, fg::ClientMessage::Op::Unsubscribe);
  EXPECT_EQ(u.subscription_ids, (std::vector<std::uint32_t>{0, 7}));
  const auto o = fg::parseClientMessage(R"({"op":"getParameters","parameterNames":[]})");
  EXPECT_EQ(o.op, fg::ClientMessage::Op::Other);
  EXPECT_EQ(o.op_name, "getParameters");
}

TEST(FoxgloveProtocol, BadClientMessagesAreNamed) {
  const auto message = [](const char* text) {
    try {
      fg::parseClientMessage(text);
    } catch (const fg::ProtocolError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("{not json").find("not JSON"), std::string::npos);
  EXPECT_EQ(message("[1,2]"), "not a JSON object");
  EXPECT_EQ(message(R"({"subscriptions":[]})"), "no string field \"op\"");
  EXPECT_EQ(message(R"({"op":"subscribe"})"), "subscribe: \"subscriptions\" is not an array");
  EXPECT_EQ(message(R"({"op":"subscribe","subscriptions":[{"channelId":1}]})"),
            "subscribe: subscriptions[0]: no \"id\"");
  EXPECT_EQ(message(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})"),
            "subscribe: subscriptions[0]: \"id\" is not an unsigned 32-bit integer");
  EXPECT_EQ(message(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})"),
            "subscribe: subscriptions[0]: \"channelId\" is not an unsigned 32-bit integer");
  EXPECT_EQ(message(R"({"op":"unsubscribe","subscriptionIds":["a"]})"),
            "unsubscribe: subscriptionIds[0] is not an unsigned 32-bit integer");
}

TEST(FoxgloveProtocol, SubscriptionsRefuseUnknownChannelsReusedIdsAndTwiceTheSameChannel) {
  fg::Subscriptions subs;
  const std::vector<std::uint32_t> known{1, 2, 3};
  EXPECT_FALSE(subs.add({10, 1}, known));
  EXPECT_EQ(subs.idFor(1), 10u);
  EXPECT_EQ(*subs.add({11, 9}, known), "subscription 11: no channel 9");
  EXPECT_EQ(*subs.add({10, 2}, known), "subscription id 10 is already in use");
  EXPECT_EQ(*subs.add({12, 1}, known), "channel 1 is already subscribed (subscription 10)");
  EXPECT_EQ(subs.size(), 1u);
  EXPECT_EQ(*subs.remove(99), "no subscription 99");
  EXPECT_FALSE(subs.remove(10));
  EXPECT_FALSE(subs.idFor(1));
  // After unsubscribing, the id and the channel may be used again.
  EXPECT_FALSE(subs.add({10, 1}, known));
}
