#include "app/replayer.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <thread>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "mcq_commonPubSubTypes.h"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"
#include "mcq_viewPubSubTypes.h"

#include "app/ground_client.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"
#include "dds/topology.hpp"
#include "mcap/mcap_reader.hpp"
#include "tool/exit_codes.hpp"

namespace mcq::ground::app {

namespace {

namespace topics = dds::topics;
using Clock = std::chrono::steady_clock;

// One replayed topic: CDR bytes of the file -> the type -> the writer.
class Channel {
 public:
  virtual ~Channel() = default;
  virtual bool publish(const std::uint8_t* data, std::size_t size) = 0;
  virtual int matched() const = 0;
  virtual bool acknowledged(std::chrono::milliseconds timeout) = 0;
};

template <typename T>
class TypedChannel final : public Channel {
 public:
  TypedChannel(dds::Node& node, const dds::Topic<T>& topic) : writer_(node.writer(topic)) {}
  bool publish(const std::uint8_t* data, std::size_t size) override {
    if (payload_.max_size < size) payload_.reserve(static_cast<std::uint32_t>(size));
    std::memcpy(payload_.data, data, size);
    payload_.length = static_cast<std::uint32_t>(size);
    payload_.pos = 0;
    if (!support_.deserialize(&payload_, &sample_)) return false;
    return writer_.write(sample_);
  }
  int matched() const override { return writer_.matched(); }
  bool acknowledged(std::chrono::milliseconds timeout) override { return writer_.waitForAcknowledgments(timeout); }

 private:
  dds::Writer<T> writer_;
  typename dds::TypeSupportOf<T>::type support_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;
  T sample_{};
};

struct Entry {
  std::string_view topic, profile;
  std::function<std::unique_ptr<Channel>(dds::Node&)> make;
};

template <typename T>
Entry entry(const dds::Topic<T>& t) {
  return {t.name, t.profile, [&t](dds::Node& n) { return std::make_unique<TypedChannel<T>>(n, t); }};
}

// Every topic of the manifest (tests check this against the topology).
const std::vector<Entry>& entries() {
  static const std::vector<Entry> all{
      entry(topics::kClock),       entry(topics::kVehicleState), entry(topics::kImu),
      entry(topics::kLidar),       entry(topics::kLidarLockstep), entry(topics::kBattery),
      entry(topics::kSimEvent),    entry(topics::kActuators),    entry(topics::kPlan),
      entry(topics::kPlanAck),     entry(topics::kCommand),      entry(topics::kCommandAck),
      entry(topics::kStatus),      entry(topics::kFlightEvent),  entry(topics::kMapRequest),
      entry(topics::kMapChunk),    entry(topics::kGroundHeartbeat), entry(topics::kDownlinkRequest),
      entry(topics::kDownlinkReply), entry(topics::kViewFrontiers), entry(topics::kViewPath),
      entry(topics::kViewMap),
  };
  return all;
}

// The entry of a channel: its topic, and the QoS profile it was recorded with where two share a name.
const Entry* entryFor(const mcap::ChannelInfo& ch) {
  const Entry* by_name = nullptr;
  const auto p = ch.metadata.find("qos_profile");
  for (const auto& e : entries()) {
    if (e.topic != ch.topic) continue;
    if (p != ch.metadata.end() && e.profile == p->second) return &e;
    if (!by_name) by_name = &e;
  }
  return by_name;
}

dds::topology::Process publisherOf(std::string_view topic) {
  for (const auto& r : dds::topology::kRoutes)
    if (r.topic == topic) return r.publisher.process;
  return dds::topology::Process::Ground;
}

Outcome fail(int code, std::string message) { return {code, std::move(message)}; }

}  // namespace

bool replayable(const std::string& topic) {
  return std::any_of(entries().begin(), entries().end(), [&](const Entry& e) { return e.topic == topic; });
}

Outcome runReplay(const ReplayConfig& c, const std::atomic<bool>& stop) {
  if (!(c.rate > 0.0) || c.rate > 1e6) return fail(tool::kExitBadInput, "--rate must be in (0, 1e6]");
  std::unique_ptr<mcap::McapReader> reader;
  try {
    reader = std::make_unique<mcap::McapReader>(c.mcap_path);
  } catch (const mcap::McapError& e) {
    return fail(tool::kExitBadInput, e.what());
  }
  // One participant per publishing role of the topology.
  std::map<dds::topology::Process, std::unique_ptr<dds::Node>> nodes;
  std::map<std::uint16_t, std::unique_ptr<Channel>> channels;
  std::map<std::string, Channel*> by_topic;
  auto channelOf = [&](std::uint16_t id) -> Channel* {
    auto it = channels.find(id);
    if (it != channels.end()) return it->second.get();
    const auto& info = reader->channels().at(id);
    const Entry* e = entryFor(info);
    if (!e) throw tool::BadInputError(c.mcap_path + ": channel " + std::to_string(id) + " is topic '" + info.topic +
                                      "', which replay does not know (not a topic of dds/topics.hpp)");
    if (info.message_encoding != "cdr")
      throw tool::BadInputError(c.mcap_path + ": channel '" + info.topic + "' is encoded '" + info.message_encoding +
                                "', not cdr");
    const auto role = publisherOf(e->topic);
    auto& node = nodes[role];
    if (!node)
      node = std::make_unique<dds::Node>(defaultIssuer() + "-replay-" + std::string(dds::topology::processName(role)),
                                         c.domain_id, role);
    auto ch = e->make(*node);
    Channel* raw = ch.get();
    channels[id] = std::move(ch);
    by_topic[info.topic] = raw;
    return raw;
  };

  std::uint64_t count = 0;
  try {
    mcap::MessageView m;
    bool have = reader->next(m);
    // The channels announced before the first message get their writers now,
    // so that --wait-for can see their readers match.
    for (const auto& [id, info] : reader->channels()) channelOf(id);
    for (const auto& t : c.wait_for) {
      auto it = by_topic.find(t);
      if (it == by_topic.end()) return fail(tool::kExitBadInput, "--wait-for " + t + ": " + c.mcap_path + " has no such channel");
      const auto until = Clock::now() + std::chrono::duration<double>(c.match_timeout_s);
      while (it->second->matched() < 1 && !stop.load()) {
        if (Clock::now() > until)
          return fail(tool::kExitRuntimeFailure, "--wait-for " + t + ": no reader matched in " +
                                                     std::to_string(static_cast<int>(c.match_timeout_s)) + " s");
        std::this_thread::sleep_for(std::chrono::milliseconds(20));  // polling a DDS status, not a delivery
      }
    }
    // Pacing: the simulator's clock samples (mission time); every other
    // sample goes out at the last clock time before it. A file without a
    // clock channel is paced by its log times (the recorder's wall clock).
    bool has_clock = false;
    for (const auto& [id, info] : reader->channels()) has_clock = has_clock || info.topic == topics::kClock.name;
    const auto start = Clock::now();
    std::uint64_t t0 = 0, t_last = 0;
    bool started = false;
    while (have && !stop.load()) {
      const bool is_clock = reader->channels().at(m.channel_id).topic == topics::kClock.name;
      const std::uint64_t t = has_clock ? (is_clock ? m.publish_time : t_last) : m.log_time;
      if (!started && (is_clock || !has_clock)) {
        t0 = t;
        started = true;
      }
      if (started && t > t_last) t_last = t;
      if (started) {
        const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(static_cast<double>(t_last - t0) * 1e-9 / c.rate));
        while (Clock::now() < due && !stop.load())
          std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(100)));
      }
      Channel* ch = channelOf(m.channel_id);
      if (!ch->publish(m.data, m.size))
        return fail(tool::kExitBadInput, c.mcap_path + ": message " + std::to_string(count) + " of '" +
                                             reader->channels().at(m.channel_id).topic + "' is not a valid CDR sample");
      ++count;
      have = reader->next(m);
    }
    // Reliable samples still in flight are delivered before the writers go.
    const auto until = Clock::now() + std::chrono::seconds(10);
    for (auto& [id, ch] : channels)
      ch->acknowledged(std::chrono::duration_cast<std::chrono::milliseconds>(
          std::max(Clock::duration::zero(), until - Clock::now())));
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    char text[256];
    std::snprintf(text, sizeof text, "replayed %llu messages on %zu topics, %.1f s of mission in %.1f s%s",
                  static_cast<unsigned long long>(count), by_topic.size(), static_cast<double>(t_last - t0) * 1e-9,
                  wall, stop.load() ? " (stopped)" : "");
    return {tool::kExitOk, text};
  } catch (const mcap::McapError& e) {
    return fail(tool::kExitBadInput, std::string(e.what()) + " after " + std::to_string(count) + " messages");
  } catch (const tool::BadInputError& e) {
    return fail(tool::kExitBadInput, e.what());
  }
}

}  // namespace mcq::ground::app
