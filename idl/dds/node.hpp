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

// The participant profile (dds/transport_env.hpp): $MCQ_DDS_HOST_ONLY=1,
// mcq.participant.host_only (UDPv4 on loopback only, nothing leaves the host),
// as a campaign's Slurm tasks do (docs/campaigns.md); $MCQ_DDS_UDP_ONLY=1,
// mcq.participant.udp_only (UDPv4 only: the ground processes of a run with
// link conditions, docs/ground-link.md); neither: mcq.participant, UDPv4.
// Throws DdsError on another value or on both.
std::string participantProfileFromEnv();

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

// Where a Writer or Reader finds its DDS entity: the node puts a new one
// there when it joins the domain again (Node::rejoin), so the application's
// Writer and Reader objects stay valid.
namespace detail {
struct WriterSlot {
  fdds::DataWriter* entity = nullptr;
};
struct ReaderSlot {
  fdds::DataReader* entity = nullptr;
};
}  // namespace detail

template <typename T>
class Writer {
 public:
  explicit Writer(std::shared_ptr<detail::WriterSlot> slot) : slot_(std::move(slot)) {}
  bool write(T& sample) { return writer()->write(&sample); }
  // Blocks until every matched reliable reader has acknowledged every sample
  // written, or the timeout passes (false). A process about to exit calls it
  // so that its last word (e.g. "the clock stopped") is not lost with it.
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1000000000),
                                     static_cast<std::uint32_t>(ns % 1000000000));
    return writer()->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  int matched() const {
    fdds::PublicationMatchedStatus s;
    writer()->get_publication_matched_status(s);
    return s.current_count;
  }
  // Readers ever matched (never goes down: a reader that joins late, such
  // as a restarted peer's, raises it even if one that left is still counted).
  int matchedTotal() const {
    fdds::PublicationMatchedStatus s;
    writer()->get_publication_matched_status(s);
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
    writer()->get_publication_matched_status(s);
    if (s.current_count <= 0) return false;
    namespace rtps = eprosima::fastrtps::rtps;
    return rtps::iHandle2GUID(s.last_subscription_handle).guidPrefix ==
           rtps::iHandle2GUID(info.publication_handle).guidPrefix;
  }
  fdds::DataWriter* raw() const { return writer(); }

 private:
  fdds::DataWriter* writer() const { return slot_->entity; }
  std::shared_ptr<detail::WriterSlot> slot_;
};

template <typename T>
class Reader {
 public:
  explicit Reader(std::shared_ptr<detail::ReaderSlot> slot) : slot_(std::move(slot)) {}
  // Takes the next valid sample; false when none is waiting.
  bool take(T& out) {
    fdds::SampleInfo info;
    while (reader()->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }
  // Same, with the sample's info (e.g. source_timestamp: when the peer wrote
  // it, to tell a latched old answer from a fresh one).
  bool take(T& out, fdds::SampleInfo& info) {
    while (reader()->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }
  int matched() const {
    fdds::SubscriptionMatchedStatus s;
    reader()->get_subscription_matched_status(s);
    return s.current_count;
  }
  // Deadline misses so far (the QoS deadline of the profile).
  int deadlineMisses() const {
    fdds::RequestedDeadlineMissedStatus s;
    reader()->get_requested_deadline_missed_status(s);
    return s.total_count;
  }
  fdds::DataReader* raw() const { return reader(); }

 private:
  fdds::DataReader* reader() const { return slot_->entity; }
  std::shared_ptr<detail::ReaderSlot> slot_;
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
    auto slot = std::make_shared<detail::WriterSlot>();
    std::function<void()> make = [this, slot, name = std::string(topic.name), profile = std::string(topic.profile)] {
      slot->entity = publisher_->create_datawriter_with_profile(topicFor<T>(name), profile);
      if (!slot->entity)
        throw DdsError("cannot create writer for " + name + " with profile " + profile + deniedNote(name.c_str(), true));
    };
    make();
    remake_.push_back(std::move(make));
    return Writer<T>(slot);
  }

  template <typename T>
  Reader<T> reader(const Topic<T>& topic) {
    auto slot = std::make_shared<detail::ReaderSlot>();
    std::function<void()> make = [this, slot, name = std::string(topic.name), profile = std::string(topic.profile)] {
      slot->entity = subscriber_->create_datareader_with_profile(topicFor<T>(name), profile);
      if (!slot->entity)
        throw DdsError("cannot create reader for " + name + " with profile " + profile + deniedNote(name.c_str(), false));
      slot->entity->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
      waitset_.attach_condition(slot->entity->get_statuscondition());
    };
    make();
    remake_.push_back(std::move(make));
    return Reader<T>(slot);
  }

  // Leaves the domain and joins it again: a new participant (a new GUID, so
  // new discovery and new secure handshakes with every peer), and every
  // writer and reader made so far made again in place, so the Writer and
  // Reader objects the application holds stay valid; what they held is gone.
  // The cure for a peer that never matches although it is there: Fast DDS
  // 2.9 has left a pair of participants unmatched for good when both came up
  // at once on a loaded machine (a recorder that heard the simulator and
  // never the flight stack; a newcomer matched that flight stack at once).
  // Call it from the thread that uses this node's writers and readers.
  // Throws DdsError as the constructor does.
  void rejoin();
  // How many times rejoin() was called.
  int rejoins() const { return rejoins_; }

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
  void join();   // participant, publisher, subscriber (qos_, domain_id_)
  void leave();  // every entity, then the participant

  std::string name_;
  topology::Process role_;
  bool secure_ = false;
  int domain_id_ = 0;
  fdds::DomainParticipantQos qos_;
  std::string keys_note_;  // for a participant that cannot be made: the key folder and identity
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  fdds::WaitSet waitset_;
  fdds::GuardCondition guard_;
  std::vector<std::function<void()>> remake_;  // every writer and reader, in the order made
  int rejoins_ = 0;
};

// When a node should join the domain again: the peer it needs (a reader's or
// writer's match) has not been matched for `after` of wall time. Checked as
// often as the caller likes; due() is true at most once per `after`.
class RejoinWatch {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RejoinWatch(std::chrono::milliseconds after, Clock::time_point now = Clock::now())
      : after_(after), since_(now) {}
  // `matched`: the peer is matched now. True when it has not been for `after`.
  bool due(bool matched, Clock::time_point now = Clock::now()) {
    if (matched) {
      since_ = now;
      return false;
    }
    if (now - since_ < after_) return false;
    since_ = now;
    return true;
  }

 private:
  std::chrono::milliseconds after_;
  Clock::time_point since_;
};

}  // namespace mcq::dds
