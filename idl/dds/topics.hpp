#pragma once
// The topic manifest: every topic of the system, its type and its QoS
// profile (idl/qos/mcq_qos.xml). docs/interfaces.md is the prose version.
// Code names topics and profiles only through these constants.

namespace mcq::dds {

struct TopicSpec {
  const char* name;     // DDS topic name
  const char* profile;  // data_writer / data_reader profile in mcq_qos.xml
};

namespace topics {
// simulator -> flight (and anyone)
inline constexpr TopicSpec kClock{"mcq/sim/clock", "mcq.control"};                 // SimClock
inline constexpr TopicSpec kVehicleState{"mcq/vehicle/state", "mcq.control"};      // VehicleState
inline constexpr TopicSpec kImu{"mcq/vehicle/imu", "mcq.imu"};                      // ImuSample
inline constexpr TopicSpec kLidar{"mcq/sensors/lidar", "mcq.scan"};                 // LidarScan (real time)
inline constexpr const char* kLidarLockstepProfile = "mcq.scan.lockstep";           // LidarScan (lockstep)
inline constexpr TopicSpec kBattery{"mcq/vehicle/battery", "mcq.telemetry"};        // BatteryState
inline constexpr TopicSpec kSimEvent{"mcq/sim/event", "mcq.event"};                 // Event
// flight -> simulator
inline constexpr TopicSpec kActuators{"mcq/actuators/command", "mcq.control"};     // ActuatorCommand
// ground <-> flight
inline constexpr TopicSpec kPlan{"mcq/mission/plan", "mcq.latched"};                // MissionPlan
inline constexpr TopicSpec kPlanAck{"mcq/mission/plan_ack", "mcq.latched"};         // PlanAck
inline constexpr TopicSpec kCommand{"mcq/mission/command", "mcq.command"};          // MissionCommand
inline constexpr TopicSpec kCommandAck{"mcq/mission/command_ack", "mcq.reply"};   // CommandAck
inline constexpr TopicSpec kStatus{"mcq/mission/status", "mcq.status"};             // MissionStatus
inline constexpr TopicSpec kFlightEvent{"mcq/flight/event", "mcq.event"};           // Event
inline constexpr TopicSpec kMapRequest{"mcq/map/request", "mcq.command"};           // MapRequest
inline constexpr TopicSpec kMapChunk{"mcq/map/chunk", "mcq.reply"};               // MapChunk
}  // namespace topics

}  // namespace mcq::dds
