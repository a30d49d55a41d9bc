#pragma once
// What the flight checks of a command before the mission sees it
// (docs/interfaces.md, "Commands"): a sequence number strictly increasing per
// issuer (a command at or below the issuer's last admitted one is a replay),
// an expiry in mission time (a command past it is stale), and a start that
// names the plan it starts (the accepted plan's id and version). Refusals are
// counted. No DDS, no clock: mission time is an argument.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "mission/command.hpp"

namespace mcq::mission {

struct CommandEnvelope {
  CommandKind kind = CommandKind::Start;
  std::string issuer;
  std::uint64_t sequence = 0;     // > 0
  std::int64_t expires_t_ns = 0;  // mission time, ns (> 0)
  std::string plan_id;            // start: the plan it starts
  std::uint32_t plan_version = 0;
};

// The plan the flight has accepted (empty id: none).
struct PlanRef {
  std::string plan_id;
  std::uint32_t version = 0;
};

// What the gate remembers, for a checkpoint: a restarted flight must not
// take a replay of a command the first one admitted.
struct CommandGateState {
  std::map<std::string, std::uint64_t> last_sequence;
  std::uint64_t refused = 0, replays = 0, stale = 0;
};

class CommandGate {
 public:
  // At most this many issuers are remembered; a new one beyond them is
  // refused (the ground names one issuer per operator or run).
  static constexpr std::size_t kMaxIssuers = 256;

  // std::nullopt: admitted (its sequence becomes the issuer's last); else why
  // it is refused ("replay: ...", "stale: ...", "start names ..."), counted.
  std::optional<std::string> admit(const CommandEnvelope& c, std::int64_t now_ns, const PlanRef& accepted);

  std::uint64_t refused() const { return refused_; }
  std::uint64_t replays() const { return replays_; }
  std::uint64_t stale() const { return stale_; }

  CommandGateState state() const { return {last_sequence_, refused_, replays_, stale_}; }
  void restore(const CommandGateState& s) {
    last_sequence_ = s.last_sequence;
    refused_ = s.refused;
    replays_ = s.replays;
    stale_ = s.stale;
  }

 private:
  std::optional<std::string> problem(const CommandEnvelope& c, std::int64_t now_ns, const PlanRef& accepted) const;
  std::map<std::string, std::uint64_t> last_sequence_;
  std::uint64_t refused_ = 0, replays_ = 0, stale_ = 0;
};

}  // namespace mcq::mission
