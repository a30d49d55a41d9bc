#pragma once
// A minimal stand-in for mcq_flight inside the test binary: a real DDS peer
// that acks or rejects plans and commands, answers map requests with given
// bytes, and publishes status, events and battery samples on demand.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/telemetry.hpp"
#include "mission/command.hpp"
#include "mission/plan.hpp"

namespace mcq::dds {
class Node;
}

namespace mcq::testing {

struct FakeFlightConfig {
  bool use_supervisor = false;   // true: plans answered by a real mission::MissionSupervisor
  bool accept_plans = true;
  std::string plan_reject_reason = "rejected";
  bool answer_commands = true;                     // false: receive, never ack
  std::map<mission::CommandKind, std::string> reject;  // kinds rejected, with reason
  std::vector<std::uint8_t> map_bytes;             // answered to a MapRequest
  std::size_t map_chunk_bytes = 256 * 1024;
  bool map_reverse_order = true;                   // send the last chunk first
};

struct ReceivedCommand {
  mission::CommandKind kind;
  std::uint32_t command_id;
  std::string issuer;
  std::uint64_t sequence = 0;
  std::int64_t expires_t_ns = 0;
  std::string plan_id;
  std::uint32_t plan_version = 0;
};

class FakeFlight {
 public:
  FakeFlight(int domain_id, FakeFlightConfig config);
  ~FakeFlight();

  // Publishers for the recorder / watcher tests (thread-safe DDS writes).
  void publishStatus(const ground::app::StatusSample& s);
  void publishFlightEvent(double t_s, std::uint32_t seq, const std::string& code, const std::string& text);
  void publishSimEvent(double t_s, std::uint32_t seq, const std::string& code, const std::string& text);
  void publishBattery(double t_s, double soc, double used_J, double capacity_J, double power_W);
  // True once a ground reader of each telemetry topic has matched.
  bool telemetryMatched() const;
  bool statusMatched() const;

  std::vector<mission::MissionPlan> plans() const;
  std::vector<ReceivedCommand> commands() const;
  int mapRequests() const;

 private:
  void loop();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  FakeFlightConfig config_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<mission::MissionPlan> plans_;
  std::vector<ReceivedCommand> commands_;
  int map_requests_ = 0;
  std::thread thread_;
};

}  // namespace mcq::testing
