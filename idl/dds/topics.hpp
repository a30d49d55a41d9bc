#pragma once
// The topic manifest: every topic of the system, its message type and its
// QoS profile (idl/qos/mcq_qos.xml). Code names topics and profiles only
// through these constants. A constant is a Topic<T>: the node layer
// (dds/node.hpp) deduces the reader's or writer's type from it, so a topic
// cannot be read or written as another type (tests/idl/test_typed_topics.cpp).
// Who publishes and who subscribes: dds/topology.hpp; the prose version,
// generated from both, is the table of docs/interfaces.md.

#include <string_view>

#include "mcq_common.h"
#include "mcq_lidar.h"
#include "mcq_mission.h"
#include "mcq_sim.h"
#include "mcq_vehicle.h"
#include "mcq_view.h"

namespace mcq::dds {

// A DDS topic whose samples are T (a fastddsgen-generated struct), written
// and read with the data_writer / data_reader profile `profile`.
template <typename T>
struct Topic {
  using Message = T;
  const char* name;     // DDS topic name
  const char* profile;  // data_writer / data_reader profile in mcq_qos.xml
};

// The IDL name of each message type and the file that declares it (the
// manifest's documentation; a type without an entry cannot make a topic).
template <typename T>
struct MessageInfo;

#define MCQ_DDS_MESSAGE(idl_file, T_)                  \
  template <>                                          \
  struct MessageInfo<msg::T_> {                        \
    static constexpr std::string_view name = #T_;      \
    static constexpr std::string_view idl = #idl_file; \
  }
MCQ_DDS_MESSAGE(mcq_common, Event);
MCQ_DDS_MESSAGE(mcq_sim, SimClock);
MCQ_DDS_MESSAGE(mcq_sim, ActuatorCommand);
MCQ_DDS_MESSAGE(mcq_sim, BatteryState);
MCQ_DDS_MESSAGE(mcq_vehicle, VehicleState);
MCQ_DDS_MESSAGE(mcq_vehicle, ImuSample);
MCQ_DDS_MESSAGE(mcq_lidar, LidarScan);
MCQ_DDS_MESSAGE(mcq_mission, MissionPlan);
MCQ_DDS_MESSAGE(mcq_mission, PlanAck);
MCQ_DDS_MESSAGE(mcq_mission, MissionCommand);
MCQ_DDS_MESSAGE(mcq_mission, CommandAck);
MCQ_DDS_MESSAGE(mcq_mission, MissionStatus);
MCQ_DDS_MESSAGE(mcq_mission, MapRequest);
MCQ_DDS_MESSAGE(mcq_mission, MapChunk);
MCQ_DDS_MESSAGE(mcq_mission, GroundHeartbeat);
MCQ_DDS_MESSAGE(mcq_mission, DownlinkRequest);
MCQ_DDS_MESSAGE(mcq_mission, DownlinkReply);
MCQ_DDS_MESSAGE(mcq_view, FrontierSets);
MCQ_DDS_MESSAGE(mcq_view, PlannedPath);
MCQ_DDS_MESSAGE(mcq_view, MapCells);
#undef MCQ_DDS_MESSAGE

namespace topics {
// simulator -> flight (and anyone)
inline constexpr Topic<msg::SimClock> kClock{"mcq/sim/clock", "mcq.control"};
inline constexpr Topic<msg::VehicleState> kVehicleState{"mcq/vehicle/state", "mcq.control"};
inline constexpr Topic<msg::ImuSample> kImu{"mcq/vehicle/imu", "mcq.imu"};
// The scan topic has two profiles: best effort when paced (real time),
// reliable in lockstep (the flight stack waits for the scan the clock announces).
inline constexpr Topic<msg::LidarScan> kLidar{"mcq/sensors/lidar", "mcq.scan"};
inline constexpr Topic<msg::LidarScan> kLidarLockstep{"mcq/sensors/lidar", "mcq.scan.lockstep"};
inline constexpr Topic<msg::BatteryState> kBattery{"mcq/vehicle/battery", "mcq.telemetry"};
inline constexpr Topic<msg::Event> kSimEvent{"mcq/sim/event", "mcq.event"};
// flight -> simulator
inline constexpr Topic<msg::ActuatorCommand> kActuators{"mcq/actuators/command", "mcq.control"};
// ground <-> flight
inline constexpr Topic<msg::MissionPlan> kPlan{"mcq/mission/plan", "mcq.latched"};
inline constexpr Topic<msg::PlanAck> kPlanAck{"mcq/mission/plan_ack", "mcq.latched"};
inline constexpr Topic<msg::MissionCommand> kCommand{"mcq/mission/command", "mcq.command"};
inline constexpr Topic<msg::CommandAck> kCommandAck{"mcq/mission/command_ack", "mcq.reply"};
inline constexpr Topic<msg::MissionStatus> kStatus{"mcq/mission/status", "mcq.status"};
inline constexpr Topic<msg::Event> kFlightEvent{"mcq/flight/event", "mcq.event"};
inline constexpr Topic<msg::MapRequest> kMapRequest{"mcq/map/request", "mcq.command"};
inline constexpr Topic<msg::MapChunk> kMapChunk{"mcq/map/chunk", "mcq.reply"};
// The ground link: the ground's heartbeat (the flight's link watch) and store
// and forward (the recorder asks for what it missed, the flight answers from
// its on-board store).
inline constexpr Topic<msg::GroundHeartbeat> kGroundHeartbeat{"mcq/ground/heartbeat", "mcq.command"};
inline constexpr Topic<msg::DownlinkRequest> kDownlinkRequest{"mcq/downlink/request", "mcq.command"};
inline constexpr Topic<msg::DownlinkReply> kDownlinkReply{"mcq/downlink/reply", "mcq.reply"};
// flight -> ground, for the live view (mcq_ground view, docs/foxglove.md):
// copies of what the exploration step holds, 1 Hz of mission time, newest only.
inline constexpr Topic<msg::FrontierSets> kViewFrontiers{"mcq/view/frontiers", "mcq.view"};
inline constexpr Topic<msg::PlannedPath> kViewPath{"mcq/view/path", "mcq.view"};
inline constexpr Topic<msg::MapCells> kViewMap{"mcq/view/map", "mcq.view"};
// The live view's readers of the simulator's state and scans: best effort,
// newest only, so a view that falls behind never holds a lockstep run up.
inline constexpr Topic<msg::VehicleState> kVehicleStateView{"mcq/vehicle/state", "mcq.view.sample"};
inline constexpr Topic<msg::LidarScan> kLidarView{"mcq/sensors/lidar", "mcq.view.sample"};
}  // namespace topics

}  // namespace mcq::dds
