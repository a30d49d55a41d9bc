#pragma once
// The Foxglove WebSocket protocol, subprotocol `foxglove.websocket.v1`
// (https://github.com/foxglove/ws-protocol, docs/spec.md): the server's
// JSON messages (serverInfo, advertise, status), the binary Message Data
// frame, the client's subscribe / unsubscribe, and one connection's
// subscriptions. No sockets here: ground/app/foxglove_server.cpp carries the
// bytes (websocketpp); this part is unit-tested alone (docs/foxglove.md).
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mcq::ground::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

// A message of a client the server cannot act on; what() says what is wrong.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One advertised channel: messages of `topic`, encoded as `encoding`, whose
// schema `schema_name` is given as `schema` text in `schema_encoding`.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding = "json";
  std::string schema_name;
  std::string schema;
  std::string schema_encoding = "jsonschema";
};

enum class StatusLevel { Info = 0, Warning = 1, Error = 2 };

// Server -> client, JSON text.
std::string serverInfo(const std::string& name, const std::string& session_id,
                       const std::map<std::string, std::string>& metadata = {});
std::string advertise(const std::vector<Channel>& channels);
std::string unadvertise(const std::vector<std::uint32_t>& channel_ids);
std::string status(StatusLevel level, const std::string& message);

// Server -> client, binary: opcode 0x01, subscription id (uint32 LE),
// receive timestamp (uint64 LE, ns), payload.
inline constexpr std::uint8_t kOpMessageData = 0x01;
std::string messageData(std::uint32_t subscription_id, std::uint64_t timestamp_ns, std::string_view payload);

// Client -> server, JSON text. Unknown ops are kept (the server answers them
// with a status) rather than refused.
struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel_id = 0;
};
struct ClientMessage {
  enum class Op { Subscribe, Unsubscribe, Other };
  Op op = Op::Other;
  std::string op_name;                       // as sent
  std::vector<Subscription> subscriptions;   // Subscribe
  std::vector<std::uint32_t> subscription_ids;  // Unsubscribe
};
// Throws ProtocolError naming the problem: not JSON, not an object, no `op`,
// a subscribe or unsubscribe whose fields are missing or not unsigned 32-bit integers.
ClientMessage parseClientMessage(std::string_view text);

// One connection's subscriptions (a client may hold one per channel; ids
// are the client's). Errors come back as text for a status message.
class Subscriptions {
 public:
  // Adds `s` unless its id is in use, its channel is already subscribed or is
  // not one of `known_channels`; returns the reason when refused.
  std::optional<std::string> add(const Subscription& s, const std::vector<std::uint32_t>& known_channels);
  // Returns the reason when `id` is not a subscription.
  std::optional<std::string> remove(std::uint32_t id);
  // The subscription id of `channel_id`, if subscribed.
  std::optional<std::uint32_t> idFor(std::uint32_t channel_id) const;
  std::size_t size() const { return by_id_.size(); }

 private:
  std::map<std::uint32_t, std::uint32_t> by_id_;       // subscription id -> channel
  std::map<std::uint32_t, std::uint32_t> by_channel_;  // channel -> subscription id
};

}  // namespace mcq::ground::foxglove
