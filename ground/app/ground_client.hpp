#pragma once
// The request/answer operations of the ground station over DDS: upload a plan
// and wait for its PlanAck, send a command and wait for its CommandAck, fetch
// the map. One DDS participant per client (per process). Every wait is
// bounded by the caller's timeout; nothing is assumed without an answer.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/outcome.hpp"
#include "mission/command.hpp"
#include "mission/command_gate.hpp"
#include "mission/plan.hpp"

namespace mcq::dds {
class Node;
}

namespace mcq::ground::app {

struct ClientConfig {
  int domain_id = 0;
  std::string issuer;  // "ground-<pid>" by default (see defaultIssuer())
  // A command expires this long (mission time) after the flight's newest
  // reported mission time (its status stamp; 0 before any status).
  double command_valid_for_s = 30.0;
  // The one-way delay of the link to the vehicle, s of wall time (`mcq_ground
  // --link-delay`; docs/ground-link.md): a wait for something that needs a
  // round trip (the flight's newest status before a command, asking again for
  // the map) allows for 2 x link_delay_s more. The caller's timeouts are its own.
  double link_delay_s = 0.0;
  // Not empty: a command or a map request is sent only once this file exists
  // (`mcq_ground --send-after FILE`): a runner starts the process ahead of
  // time, so that its discovery (tens of seconds over a delayed link) is done
  // when the answer is wanted; the timeout counts from then. `stop` (a
  // signal) ends the wait.
  std::string send_after_file;
  const std::atomic<bool>* stop = nullptr;
};

// "ground-<pid>".
std::string defaultIssuer();
// Unique within this process and, in practice, across restarts of it
// (wall-clock microseconds plus a counter); never 0.
std::uint32_t nextCommandId();
// A command's sequence number: wall-clock microseconds since the epoch,
// strictly increasing within the process, so an issuer's commands keep
// increasing across restarts of the ground (the flight refuses any at or
// below the issuer's last as a replay).
std::uint64_t nextCommandSequence();

struct MapResult {
  Outcome outcome;
  std::vector<std::uint8_t> bytes;  // the .bt file, when outcome is kExitOk
  double resolution_m = 0.0;
  std::uint32_t chunks = 0;
};

class GroundClient {
 public:
  using Config = ClientConfig;
  explicit GroundClient(const Config& config);
  ~GroundClient();
  GroundClient(const GroundClient&) = delete;
  GroundClient& operator=(const GroundClient&) = delete;

  // Publishes the plan (latched: a flight that starts later still gets it)
  // and waits for the PlanAck with the same (plan_id, version).
  Outcome upload(const mission::MissionPlan& plan, double timeout_s);

  // Sends the command once both ends have matched, waits for the CommandAck
  // with the same command_id and issuer. It carries the next sequence number
  // and an expiry of the flight's newest reported mission time plus
  // config.command_valid_for_s; a start names `plan` (required for a start).
  Outcome command(mission::CommandKind kind, double timeout_s, const mission::PlanRef& plan = {});

  // MapRequest, then every MapChunk of that request.
  MapResult fetchMap(double timeout_s);

  const Config& config() const { return config_; }

 private:
  // Waits for config.send_after_file (if any); false if stopped first.
  bool awaitSendAfter();
  Config config_;
  std::unique_ptr<dds::Node> node_;
};

}  // namespace mcq::ground::app
