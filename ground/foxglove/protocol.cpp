#include "foxglove/protocol.hpp"

#include <algorithm>
#include <limits>

#include <nlohmann/json.hpp>

namespace mcq::ground::foxglove {

using nlohmann::json;

std::string serverInfo(const std::string& name, const std::string& session_id,
                       const std::map<std::string, std::string>& metadata) {
  json j{{"op", "serverInfo"},
         {"name", name},
         {"capabilities", json::array()},
         {"sessionId", session_id}};
  if (!metadata.empty()) j["metadata"] = metadata;
  return j.dump();
}

std::string advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise(const std::vector<std::uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string status(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

std::string messageData(std::uint32_t subscription_id, std::uint64_t timestamp_ns, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(static_cast<char>(kOpMessageData));
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((subscription_id >> (8 * i)) & 0xFFu));
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((timestamp_ns >> (8 * i)) & 0xFFu));
  out.append(payload.data(), payload.size());
  return out;
}

namespace {
std::uint32_t uint32Field(const json& obj, const char* field, const std::string& where) {
  const auto it = obj.find(field);
  if (it == obj.end()) throw ProtocolError(where + ": no \"" + field + "\"");
  if (!it->is_number_integer() || it->get<std::int64_t>() < 0 ||
      it->get<std::int64_t>() > std::numeric_limits<std::uint32_t>::max())
    throw ProtocolError(where + ": \"" + field + "\" is not an unsigned 32-bit integer");
  return static_cast<std::uint32_t>(it->get<std::int64_t>());
}
const json& arrayField(const json& obj, const char* field, const std::string& op) {
  const auto it = obj.find(field);
  if (it == obj.end() || !it->is_array()) throw ProtocolError(op + ": \"" + field + "\" is not an array");
  return *it;
}
}  // namespace

ClientMessage parseClientMessage(std::string_view text) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    throw ProtocolError(std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) throw ProtocolError("not a JSON object");
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) throw ProtocolError("no string field \"op\"");
  ClientMessage m;
  m.op_name = op->get<std::string>();
  if (m.op_name == "subscribe") {
    m.op = ClientMessage::Op::Subscribe;
    const auto& subs = arrayField(j, "subscriptions", m.op_name);
    for (std::size_t i = 0; i < subs.size(); ++i) {
      const std::string where = "subscribe: subscriptions[" + std::to_string(i) + "]";
      if (!subs[i].is_object()) throw ProtocolError(where + " is not an object");
      m.subscriptions.push_back({uint32Field(subs[i], "id", where), uint32Field(subs[i], "channelId", where)});
    }
  } else if (m.op_name == "unsubscribe") {
    m.op = ClientMessage::Op::Unsubscribe;
    const auto& ids = arrayField(j, "subscriptionIds", m.op_name);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const auto& v = ids[i];
      if (!v.is_number_integer() || v.get<std::int64_t>() < 0 ||
          v.get<std::int64_t>() > std::numeric_limits<std::uint32_t>::max())
        throw ProtocolError("unsubscribe: subscriptionIds[" + std::to_string(i) +
                            "] is not an unsigned 32-bit integer");
      m.subscription_ids.push_back(static_cast<std::uint32_t>(v.get<std::int64_t>()));
    }
  }
  return m;
}

std::optional<std::string> Subscriptions::add(const Subscription& s, const std::vector<std::uint32_t>& known) {
  if (std::find(known.begin(), known.end(), s.channel_id) == known.end())
    return "subscription " + std::to_string(s.id) + ": no channel " + std::to_string(s.channel_id);
  if (by_id_.count(s.id)) return "subscription id " + std::to_string(s.id) + " is already in use";
  if (by_channel_.count(s.channel_id))
    return "channel " + std::to_string(s.channel_id) + " is already subscribed (subscription " +
           std::to_string(by_channel_.at(s.channel_id)) + ")";
  by_id_[s.id] = s.channel_id;
  by_channel_[s.channel_id] = s.id;
  return std::nullopt;
}

std::optional<std::string> Subscriptions::remove(std::uint32_t id) {
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) return "no subscription " + std::to_string(id);
  by_channel_.erase(it->second);
  by_id_.erase(it);
  return std::nullopt;
}

std::optional<std::uint32_t> Subscriptions::idFor(std::uint32_t channel_id) const {
  const auto it = by_channel_.find(channel_id);
  if (it == by_channel_.end()) return std::nullopt;
  return it->second;
}

}  // namespace mcq::ground::foxglove
