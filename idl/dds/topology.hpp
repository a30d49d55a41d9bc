#pragma once
// The wiring of the three processes: for every topic of the manifest
// (dds/topics.hpp), which process publishes it and which subscribe, written
// apart from the processes themselves (F Prime's topology file).
// docs/interfaces.md's topic table is this table as markdown
// (`mcq_topology_table` prints it; tests/idl checks the document against it
// and the manifest against it).

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "dds/topics.hpp"

namespace mcq::dds::topology {

enum class Process { Sim, Flight, Ground };

constexpr std::string_view processName(Process p) {
  switch (p) {
    case Process::Sim: return "mcq_sim";
    case Process::Flight: return "mcq_flight";
    case Process::Ground: return "mcq_ground";
  }
  return "?";
}

// One end of a topic: a process and, for the reader of the document, which
// part of it ("upload", "record", "(2 Hz)"; empty: the process as a whole).
struct Endpoint {
  Process process = Process::Ground;
  std::string_view role;
};

struct Route {
  std::string_view topic;    // DDS topic name
  std::string_view type;     // IDL struct
  std::string_view idl;      // IDL file (without .idl)
  std::string_view profile;  // QoS profile
  std::string_view when;     // when this profile is used; empty: always
  Endpoint publisher;
  std::array<Endpoint, 2> subscribers;
  std::size_t subscriber_count;
};

template <typename T>
constexpr Route route(const Topic<T>& t, std::string_view when, Endpoint publisher, Endpoint subscriber) {
  return {t.name, MessageInfo<T>::name, MessageInfo<T>::idl, t.profile, when, publisher, {subscriber, {}}, 1};
}
template <typename T>
constexpr Route route(const Topic<T>& t, std::string_view when, Endpoint publisher, Endpoint s1, Endpoint s2) {
  return {t.name, MessageInfo<T>::name, MessageInfo<T>::idl, t.profile, when, publisher, {s1, s2}, 2};
}

inline constexpr Process kSim = Process::Sim;
inline constexpr Process kFlight = Process::Flight;
inline constexpr Process kGround = Process::Ground;

// clang-format off
inline constexpr std::array kRoutes{
  route(topics::kClock,         "",          {kSim, ""},                    {kFlight, ""}, {kGround, "record"}),
  route(topics::kVehicleState,  "",          {kSim, "(estimator)"},         {kFlight, ""}, {kGround, "record"}),
  route(topics::kImu,           "",          {kSim, "(IMU + AHRS)"},        {kFlight, ""}, {kGround, "record"}),
  route(topics::kLidar,         "real time", {kSim, ""},                    {kFlight, ""}, {kGround, "record"}),
  route(topics::kLidarLockstep, "lockstep",  {kSim, ""},                    {kFlight, ""}, {kGround, "record"}),
  route(topics::kBattery,       "",          {kSim, ""},                    {kFlight, ""}, {kGround, "record"}),
  route(topics::kSimEvent,      "",          {kSim, ""},                    {kGround, "record"}),
  route(topics::kActuators,     "",          {kFlight, ""},                 {kSim, ""}, {kGround, "record"}),
  route(topics::kPlan,          "",          {kGround, "upload"},           {kFlight, ""}, {kGround, "record"}),
  route(topics::kPlanAck,       "",          {kFlight, ""},                 {kGround, "upload / record"}),
  route(topics::kCommand,       "",          {kGround, "(start, pause, ...)"}, {kFlight, ""}, {kGround, "record"}),
  route(topics::kCommandAck,    "",          {kFlight, ""},                 {kGround, "(start, pause, ...) / record"}),
  route(topics::kStatus,        "",          {kFlight, "(2 Hz)"},           {kGround, "watch / record / view"}),
  route(topics::kFlightEvent,   "",          {kFlight, ""},                 {kGround, "record"}),
  route(topics::kMapRequest,    "",          {kGround, "map get"},          {kFlight, ""}, {kGround, "record"}),
  route(topics::kMapChunk,      "",          {kFlight, ""},                 {kGround, "map get / record"}),
  route(topics::kGroundHeartbeat, "",        {kGround, "record"},           {kFlight, ""}),
  route(topics::kDownlinkRequest, "",        {kGround, "record"},           {kFlight, ""}),
  route(topics::kDownlinkReply,   "",        {kFlight, ""},                 {kGround, "record"}),
  route(topics::kViewFrontiers, "",          {kFlight, "(1 Hz)"},           {kGround, "view"}),
  route(topics::kViewPath,      "",          {kFlight, "(1 Hz)"},           {kGround, "view"}),
  route(topics::kViewMap,       "",          {kFlight, "(1 Hz)"},           {kGround, "view"}),
  route(topics::kVehicleStateView, "view",   {kSim, "(estimator)"},         {kGround, "view"}),
  route(topics::kLidarView,     "view",      {kSim, ""},                    {kGround, "view"}),
};
// clang-format on

// Direction queries on the table.
constexpr bool publishes(Process p, std::string_view topic) {
  for (const auto& r : kRoutes)
    if (r.topic == topic && r.publisher.process == p) return true;
  return false;
}
constexpr bool subscribes(Process p, std::string_view topic) {
  for (const auto& r : kRoutes)
    if (r.topic == topic)
      for (std::size_t i = 0; i < r.subscriber_count; ++i)
        if (r.subscribers[i].process == p) return true;
  return false;
}

inline std::string endpointText(const Endpoint& e) {
  std::string s(processName(e.process));
  if (!e.role.empty()) s.append(" ").append(e.role);
  return s;
}

// The topic table of docs/interfaces.md, one row per route.
inline std::string markdownTable() {
  std::string out = "| topic | type (idl) | QoS profile | publisher | subscribers |\n|---|---|---|---|---|\n";
  for (const auto& r : kRoutes) {
    out.append("| `").append(r.topic).append("` | `").append(r.type).append("` (").append(r.idl).append(") | `");
    out.append(r.profile).append("`");
    if (!r.when.empty()) out.append(" (").append(r.when).append(")");
    out.append(" | ").append(endpointText(r.publisher)).append(" | ");
    for (std::size_t i = 0; i < r.subscriber_count; ++i) {
      if (i > 0) out.append(", ");
      out.append(endpointText(r.subscribers[i]));
    }
    out.append(" |\n");
  }
  return out;
}

}  // namespace mcq::dds::topology
