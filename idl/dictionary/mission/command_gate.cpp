#include "mission/command_gate.hpp"

#include <cstdio>

namespace mcq::mission {

namespace {
std::string seconds(std::int64_t ns) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f s", static_cast<double>(ns) * 1e-9);
  return b;
}
}  // namespace

std::optional<std::string> CommandGate::problem(const CommandEnvelope& c, std::int64_t now_ns,
                                                const PlanRef& accepted) const {
  if (c.issuer.empty()) return std::string("no issuer");
  if (c.sequence == 0) return std::string("no sequence number (0)");
  if (c.expires_t_ns <= 0) return std::string("no expiry (expires_t_ns ") + std::to_string(c.expires_t_ns) + ")";
  const auto it = last_sequence_.find(c.issuer);
  if (it != last_sequence_.end() && c.sequence <= it->second)
    return "replay: sequence " + std::to_string(c.sequence) + " of " + c.issuer + " is not above its last, " +
           std::to_string(it->second);
  if (it == last_sequence_.end() && last_sequence_.size() >= kMaxIssuers)
    return "too many issuers (" + std::to_string(kMaxIssuers) + ")";
  if (now_ns > c.expires_t_ns)
    return "stale: expired at mission time " + seconds(c.expires_t_ns) + ", now " + seconds(now_ns);
  if (c.kind == CommandKind::Start) {
    if (c.plan_id.empty()) return std::string("start names no plan");
    if (c.plan_id != accepted.plan_id || c.plan_version != accepted.version)
      return "start names plan '" + c.plan_id + "' v" + std::to_string(c.plan_version) + ", the accepted plan is " +
             (accepted.plan_id.empty() ? std::string("none")
                                       : "'" + accepted.plan_id + "' v" + std::to_string(accepted.version));
  }
  return std::nullopt;
}

std::optional<std::string> CommandGate::admit(const CommandEnvelope& c, std::int64_t now_ns, const PlanRef& accepted) {
  auto why = problem(c, now_ns, accepted);
  if (why) {
    ++refused_;
    if (why->rfind("replay", 0) == 0) ++replays_;
    if (why->rfind("stale", 0) == 0) ++stale_;
    return why;
  }
  last_sequence_[c.issuer] = c.sequence;
  return std::nullopt;
}

}  // namespace mcq::mission
