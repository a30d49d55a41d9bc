#pragma once
// The recorder's mission.mcap (docs/mcap.md): every sample `mcq_ground
// record` receives, as the CDR bytes of the wire (the fastddsgen type's
// serialisation, with its 4-byte encapsulation header), one MCAP channel per
// topic, one schema per message type (encoding "omgidl": the IDL text of the
// type's file with its includes inlined, dds/idl_schema.hpp).
//
// A write failure (a full disk) never stops the recording: the log stops,
// error() names the file and the reason, and the CSV files go on.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "dds/idl_schema.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"
#include "mcap/mcap_writer.hpp"

namespace mcq::ground::app {

inline constexpr const char* kMissionMcap = "mission.mcap";

namespace detail {
template <typename T, typename = void>
struct HasStamp : std::false_type {};
template <typename T>
struct HasStamp<T, std::void_t<decltype(std::declval<const T&>().stamp().t_ns())>> : std::true_type {};
}  // namespace detail

// The sample's own time (Stamp.t_ns, mission clock) where its type has one, else 0.
template <typename T>
std::uint64_t publishTimeNs(const T& sample) {
  if constexpr (detail::HasStamp<T>::value) {
    const auto t = sample.stamp().t_ns();
    return t > 0 ? static_cast<std::uint64_t>(t) : 0;
  } else {
    return 0;
  }
}

class MissionLog {
 public:
  // Creates path. Throws mcap::McapError naming it when it cannot.
  explicit MissionLog(const std::string& path) : writer_(std::make_unique<mcap::McapWriter>(path)) {}

  // A channel for the topic (its schema added once per message type); 0 once the log has failed.
  template <typename T>
  std::uint16_t channel(const dds::Topic<T>& topic) {
    if (!writer_) return 0;
    using Info = dds::MessageInfo<T>;
    try {
      const std::string type = "mcq::msg::" + std::string(Info::name);
      auto it = schemas_.find(type);
      if (it == schemas_.end()) {
        const std::string_view text = dds::idlSchemaText(Info::idl);
        if (text.empty()) throw mcap::McapError("no IDL text for " + std::string(Info::idl) + ".idl");
        it = schemas_.emplace(type, writer_->addSchema(type, "omgidl", std::string(text))).first;
      }
      return writer_->addChannel(it->second, topic.name, "cdr", {{"qos_profile", topic.profile}});
    } catch (const mcap::McapError& e) {
      fail(e.what());
      return 0;
    }
  }

  // Serialises the sample as on the wire and appends it (log time: now).
  template <typename T>
  void write(std::uint16_t channel_id, T& sample) {
    if (!writer_ || channel_id == 0) return;
    static typename dds::TypeSupportOf<T>::type support;
    const std::uint32_t size = support.getSerializedSizeProvider(&sample)();
    if (payload_.max_size < size) payload_.reserve(size);
    payload_.length = 0;
    payload_.pos = 0;
    if (!support.serialize(&sample, &payload_)) {
      fail("cannot serialise a " + std::string(dds::MessageInfo<T>::name) + " sample");
      return;
    }
    const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();
    try {
      writer_->write(channel_id, static_cast<std::uint64_t>(now), publishTimeNs(sample), payload_.data,
                     payload_.length);
    } catch (const mcap::McapError& e) {
      fail(e.what());
    }
  }

  // Writes the summary and closes the file; false (error() says why) on a failure.
  bool finish() {
    if (!writer_) return false;
    try {
      writer_->finish();
      return true;
    } catch (const mcap::McapError& e) {
      fail(e.what());
      return false;
    }
  }

  bool ok() const { return writer_ != nullptr; }
  const std::string& error() const { return error_; }
  std::uint64_t messages() const { return messages_ + (writer_ ? writer_->messageCount() : 0); }
  // Set once by a failure, cleared by taking it (the recorder notes it once).
  std::optional<std::string> takeNewError() { return std::exchange(new_error_, std::nullopt); }

 private:
  void fail(const std::string& what) {
    if (writer_) messages_ = writer_->messageCount();
    error_ = what;
    new_error_ = what;
    writer_.reset();  // the destructor does not try to finish a failed file
  }

  std::unique_ptr<mcap::McapWriter> writer_;
  std::map<std::string, std::uint16_t> schemas_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;
  std::string error_;
  std::optional<std::string> new_error_;
  std::uint64_t messages_ = 0;
};

}  // namespace mcq::ground::app
