#pragma once
// One DDS participant per process, with typed writers and readers created
// from the topic manifest's QoS profiles. This is the only place that knows
// the Fast DDS entity lifecycle: participant, type, topic, publisher /
// subscriber, writer / reader, all checked, torn down with
// delete_contained_entities.

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds/topics.hpp"
#include "dds/topology.hpp"
#include "security/security.hpp"
#include "mcq_commonPubSubTypes.h"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"
#include "mcq_viewPubSubTypes.h"

namespace mcq::dds {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The QoS XML: $MCQ_QOS_FILE, else share/mcq/mcq_qos.xml next to the binary's
// folder, else the source tree's copy.
std::string qosFilePath();

// Domain id: $MCQ_DOMAIN (0..232) or the given default.
int domainIdFromEnv(int fallback = 0);

// $MCQ_DDS_HOST_ONLY=1: participants use the profile mcq.participant.host_only
// (shared memory only, nothing leaves the host), as a campaign's Slurm tasks
// do (docs/campaigns.md). Unset or 0: shared memory and UDP. Throws DdsError
// on another value.
bool hostOnlyFromEnv();

// The fastddsgen-generated TopicDataType of each message type of the manifest.
template <typename T>
struct TypeSupportOf;
#define MCQ_DDS_TYPE_SUPPORT(T_)                                      \
  template <>                                                         \
  struct TypeSupportOf<msg::T_> {                                     \
    using type = msg::T_##PubSubType;                                 \
    static_assert(std::is_same_v<msg::T_##PubSubType::type, msg::T_>); \
  }
MCQ_DDS_TYPE_SUPPORT(Event);
MCQ_DDS_TYPE_SUPPORT(SimClock);
MCQ_DDS_TYPE_SUPPORT(ActuatorCommand);
MCQ_DDS_TYPE_SUPPORT(BatteryState);
MCQ_DDS_TYPE_SUPPORT(VehicleState);
MCQ_DDS_TYPE_SUPPORT(ImuSample);
MCQ_DDS_TYPE_SUPPORT(LidarScan);
MCQ_DDS_TYPE_SUPPORT(MissionPlan);
MCQ_DDS_TYPE_SUPPORT(PlanAck);
MCQ_DDS_TYPE_SUPPORT(MissionCommand);
MCQ_DDS_TYPE_SUPPORT(CommandAck);
MCQ_DDS_TYPE_SUPPORT(MissionStatus);
MCQ_DDS_TYPE_SUPPORT(MapRequest);
MCQ_DDS_TYPE_SUPPORT(MapChunk);
MCQ_DDS_TYPE_SUPPORT(GroundHeartbeat);
MCQ_DDS_TYPE_SUPPORT(DownlinkRequest);
MCQ_DDS_TYPE_SUPPORT(DownlinkReply);
MCQ_DDS_TYPE_SUPPORT(FrontierSets);
MCQ_DDS_TYPE_SUPPORT(PlannedPath);
MCQ_DDS_TYPE_SUPPORT(MapCells);
#undef MCQ_DDS_TYPE_SUPPORT

template <typename T>
class Writer {
 public:
  explicit Writer(fdds::DataWriter* w) : writer_(w) {}
  bool write(T& sample) { return writer_->write(&sample); }
  // Blocks until every matched reliable reader has acknowledged every sample
  // written, or the timeout passes (false). A process about to exit calls it
  // so that its last word (e.g. "the clock stopped") is not lost with it.
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1000000000),
                                     static_cast<std::uint32_t>(ns % 1000000000));
    return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  int matched() const {
    fdds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  // Readers ever matched (never goes down: a reader that joins late, such
  // as a restarted peer's, raises it even if one that left is still counted).
  int matchedTotal() const {
    fdds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.total_count;
  }
  // True if the reader this writer matched most recently belongs to the
  // participant that wrote the sample described by `info` (e.g. a command):
  // on a volatile topic a reply written before that match is lost for good,
  // and discovery is not symmetric (the requester may see us long before we
  // see its reader). Fast DDS 2.9 does not implement
  // get_matched_subscriptions(), so only the last match can be checked:
  // false negatives if another reader matched since (callers bound the wait).
  bool lastMatchIsSenderOf(const fdds::SampleInfo& info) const {
    fdds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    if (s.current_count <= 0) return false;
    namespace rtps = eprosima::fastrtps::rtps;
    return rtps::iHandle2GUID(s.last_subscription_handle).guidPrefix ==
           rtps::iHandle2GUID(info.publication_handle).guidPrefix;
  }
  fdds::DataWriter* raw() const { return writer_; }

 private:
  fdds::DataWriter* writer_;
};

template <typename T>
class Reader {
 public:
  explicit Reader(fdds::DataReader* r) : reader_(r) {}
  // Takes the next valid sample; false when none is waiting.
  bool take(T& out) {
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }
  // Same, with the sample's info (e.g. source_timestamp: when the peer wrote
  // it, to tell a latched old answer from a fresh one).
  bool take(T& out, fdds::SampleInfo& info) {
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }
  int matched() const {
    fdds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  // Deadline misses so far (the QoS deadline of the profile).
  int deadlineMisses() const {
    fdds::RequestedDeadlineMissedStatus s;
    reader_->get_requested_deadline_missed_status(s);
    return s.total_count;
  }
  fdds::DataReader* raw() const { return reader_; }

 private:
  fdds::DataReader* reader_;
};

class Node {
 public:
  // Creates the participant (profile "mcq.participant") on the domain, as
  // `role` of the topology: with DDS-Security on (the default) it
  // authenticates with that role's identity of the key folder, and may write
  // and read only what the role's permissions allow (docs/security.md). A
  // missing or bad key folder throws security::SecurityError naming the file.
  Node(const std::string& name, int domain_id, topology::Process role,
       const security::Settings& security = security::processSettings());
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // The type of the writer or reader is the topic's (dds/topics.hpp):
  // node.writer(topics::kPlan) is a Writer<msg::MissionPlan>, and no other
  // type can be asked of that topic.
  template <typename T>
  Writer<T> writer(const Topic<T>& topic) {
    fdds::DataWriter* w = publisher_->create_datawriter_with_profile(topicFor<T>(topic.name), topic.profile);
    if (!w) throw DdsError(std::string("cannot create writer for ") + topic.name + " with profile " + topic.profile +
                           deniedNote(topic.name, true));
    return Writer<T>(w);
  }

  template <typename T>
  Reader<T> reader(const Topic<T>& topic) {
    fdds::DataReader* r = subscriber_->create_datareader_with_profile(topicFor<T>(topic.name), topic.profile);
    if (!r) throw DdsError(std::string("cannot create reader for ") + topic.name + " with profile " + topic.profile +
                           deniedNote(topic.name, false));
    r->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(r->get_statuscondition());
    return Reader<T>(r);
  }

  // Blocks until a reader has data, wake() is called, or the timeout passes.
  // Returns false on timeout.
  bool wait(std::chrono::milliseconds timeout);
  // Wakes a wait() from another thread (GuardCondition).
  void wake();

  fdds::DomainParticipant* participant() const { return participant_; }
  const std::string& name() const { return name_; }
  topology::Process role() const { return role_; }
  bool secure() const { return secure_; }

 private:
  template <typename T>
  fdds::Topic* topicFor(const std::string& topic_name) {
    fdds::TypeSupport type(new typename TypeSupportOf<T>::type());
    auto it = topics_.find(topic_name);
    if (it != topics_.end()) {
      if (it->second->get_type_name() != type.get_type_name())
        throw DdsError("topic " + topic_name + " is " + it->second->get_type_name() + ", not " + type.get_type_name());
      return it->second;
    }
    if (participant_->find_type(type.get_type_name()) == nullptr) {
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
        throw DdsError("cannot register type " + type.get_type_name());
    }
    fdds::Topic* t = participant_->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!t) throw DdsError("cannot create topic " + topic_name);
    topics_[topic_name] = t;
    return t;
  }

  // ": the permissions of <role> do not allow it" when security is on and
  // the topology does not give the role that direction on the topic.
  std::string deniedNote(const char* topic, bool write) const;

  std::string name_;
  topology::Process role_;
  bool secure_ = false;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  fdds::WaitSet waitset_;
  fdds::GuardCondition guard_;
};

}  // namespace mcq::dds
