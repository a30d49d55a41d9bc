// The typed topic manifest (idl/dds/topics.hpp) and the node API that takes
// it (idl/dds/node.hpp): the type of a reader or writer is the topic's, and
// asking a topic for another type does not compile. What cannot compile is
// checked here with traits; tests/idl/compile_check builds the same mistake
// for real and expects the compiler to refuse it.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include "dds/node.hpp"
#include "dds/topics.hpp"

namespace mcq {
namespace {

using dds::Node;
using dds::Reader;
using dds::Topic;
using dds::Writer;

// node.reader<T>(topic) / node.writer<T>(topic) with T given explicitly.
template <typename T, typename TopicT, typename = void>
struct CanReadAs : std::false_type {};
template <typename T, typename TopicT>
struct CanReadAs<T, TopicT, std::void_t<decltype(std::declval<Node&>().reader<T>(std::declval<const TopicT&>()))>>
    : std::true_type {};
template <typename T, typename TopicT, typename = void>
struct CanWriteAs : std::false_type {};
template <typename T, typename TopicT>
struct CanWriteAs<T, TopicT, std::void_t<decltype(std::declval<Node&>().writer<T>(std::declval<const TopicT&>()))>>
    : std::true_type {};

template <typename TopicT>
using ReaderOf = decltype(std::declval<Node&>().reader(std::declval<const TopicT&>()));
template <typename TopicT>
using WriterOf = decltype(std::declval<Node&>().writer(std::declval<const TopicT&>()));

using ClockTopic = std::remove_cv_t<decltype(dds::topics::kClock)>;
using ImuTopic = std::remove_cv_t<decltype(dds::topics::kImu)>;
using PlanTopic = std::remove_cv_t<decltype(dds::topics::kPlan)>;

// The type is deduced from the topic.
static_assert(std::is_same_v<ReaderOf<ClockTopic>, Reader<msg::SimClock>>);
static_assert(std::is_same_v<WriterOf<PlanTopic>, Writer<msg::MissionPlan>>);
static_assert(std::is_same_v<ReaderOf<decltype(dds::topics::kLidarLockstep)>, Reader<msg::LidarScan>>);
static_assert(std::is_same_v<WriterOf<decltype(dds::topics::kFlightEvent)>, Writer<msg::Event>>);
// Naming the right type is allowed, naming another is not.
static_assert(CanReadAs<msg::SimClock, ClockTopic>::value);
static_assert(!CanReadAs<msg::ImuSample, ClockTopic>::value);
static_assert(!CanReadAs<msg::SimClock, ImuTopic>::value);
static_assert(CanWriteAs<msg::MissionPlan, PlanTopic>::value);
static_assert(!CanWriteAs<msg::PlanAck, PlanTopic>::value);
// The former spelling, a PubSubType as the template argument, no longer compiles.
static_assert(!CanReadAs<msg::SimClockPubSubType, ClockTopic>::value);
// A reader of one type is not a reader of another.
static_assert(!std::is_convertible_v<Reader<msg::SimClock>, Reader<msg::ImuSample>>);
static_assert(!std::is_convertible_v<Writer<msg::MissionPlan>, Writer<msg::PlanAck>>);
// A topic of one type is not a topic of another.
static_assert(!std::is_convertible_v<ClockTopic, Topic<msg::ImuSample>>);
// Each message type of the manifest has its generated type support.
static_assert(std::is_same_v<dds::TypeSupportOf<msg::MapChunk>::type, msg::MapChunkPubSubType>);

// The type support names the type as the IDL does (module mcq::msg).
template <typename T>
std::string registeredName(const Topic<T>&) {
  typename dds::TypeSupportOf<T>::type support;
  return support.getName();
}

TEST(TypedTopics, TheTypeSupportOfEachTopicIsItsIdlType) {
  EXPECT_EQ(registeredName(dds::topics::kClock), "mcq::msg::SimClock");
  EXPECT_EQ(registeredName(dds::topics::kVehicleState), "mcq::msg::VehicleState");
  EXPECT_EQ(registeredName(dds::topics::kImu), "mcq::msg::ImuSample");
  EXPECT_EQ(registeredName(dds::topics::kLidar), "mcq::msg::LidarScan");
  EXPECT_EQ(registeredName(dds::topics::kBattery), "mcq::msg::BatteryState");
  EXPECT_EQ(registeredName(dds::topics::kActuators), "mcq::msg::ActuatorCommand");
  EXPECT_EQ(registeredName(dds::topics::kPlanAck), "mcq::msg::PlanAck");
  EXPECT_EQ(registeredName(dds::topics::kCommand), "mcq::msg::MissionCommand");
  EXPECT_EQ(registeredName(dds::topics::kCommandAck), "mcq::msg::CommandAck");
  EXPECT_EQ(registeredName(dds::topics::kStatus), "mcq::msg::MissionStatus");
  EXPECT_EQ(registeredName(dds::topics::kSimEvent), "mcq::msg::Event");
  EXPECT_EQ(registeredName(dds::topics::kMapRequest), "mcq::msg::MapRequest");
  EXPECT_EQ(registeredName(dds::topics::kMapChunk), "mcq::msg::MapChunk");
  EXPECT_EQ(registeredName(dds::topics::kViewFrontiers), "mcq::msg::FrontierSets");
  EXPECT_EQ(registeredName(dds::topics::kViewPath), "mcq::msg::PlannedPath");
  EXPECT_EQ(registeredName(dds::topics::kViewMap), "mcq::msg::MapCells");
  EXPECT_EQ(registeredName(dds::topics::kVehicleStateView), "mcq::msg::VehicleState");
  EXPECT_EQ(registeredName(dds::topics::kLidarView), "mcq::msg::LidarScan");
}

TEST(TypedTopics, MessageInfoNamesTheTypeAndItsIdlFile) {
  EXPECT_EQ(dds::MessageInfo<msg::SimClock>::name, "SimClock");
  EXPECT_EQ(dds::MessageInfo<msg::SimClock>::idl, "mcq_sim");
  EXPECT_EQ(dds::MessageInfo<msg::LidarScan>::idl, "mcq_lidar");
  EXPECT_EQ(dds::MessageInfo<msg::MissionStatus>::idl, "mcq_mission");
  EXPECT_EQ(dds::MessageInfo<msg::Event>::idl, "mcq_common");
  EXPECT_EQ(dds::MessageInfo<msg::MapCells>::idl, "mcq_view");
}

}  // namespace
}  // namespace mcq
