#pragma once
// The transports a participant uses, from the environment, read the same way
// by the participants (dds/node.cpp: the participant profile) and by the
// scenario runner that records them in machine.txt. Header-only, no Fast DDS.
//   $MCQ_DDS_HOST_ONLY=1  profile mcq.participant.host_only: UDPv4 on the
//                         loopback interface only (a campaign's Slurm tasks,
//                         docs/campaigns.md)
//   $MCQ_DDS_UDP_ONLY=1   profile mcq.participant.udp_only: UDPv4 only (the
//                         ground processes of a run with link conditions, in
//                         their own network namespace, docs/ground-link.md)
//   neither               profile mcq.participant: UDPv4 (no shared memory:
//                         idl/qos/mcq_qos.xml says why)
#include <cstdlib>
#include <optional>
#include <string>

namespace mcq::dds {

namespace detail {
// true for "1", false when unset, empty or "0", nullopt for any other value.
inline std::optional<bool> flagFromEnv(const char* name) {
  const char* env = std::getenv(name);
  if (!env || !*env || std::string(env) == "0") return false;
  if (std::string(env) == "1") return true;
  return std::nullopt;
}
}  // namespace detail

inline std::optional<bool> hostOnlyTransportsFromEnv() { return detail::flagFromEnv("MCQ_DDS_HOST_ONLY"); }
inline std::optional<bool> udpOnlyTransportsFromEnv() { return detail::flagFromEnv("MCQ_DDS_UDP_ONLY"); }

// The participant profile the environment asks for, or the reason it asks for
// none (a value other than 0 or 1, or both variables set).
struct TransportChoice {
  std::string profile;  // empty: error holds why
  std::string error;
};

inline TransportChoice transportsFromEnv() {
  const auto host = hostOnlyTransportsFromEnv();
  const auto udp = udpOnlyTransportsFromEnv();
  if (!host) return {"", std::string("MCQ_DDS_HOST_ONLY must be 0 or 1, got '") + std::getenv("MCQ_DDS_HOST_ONLY") + "'"};
  if (!udp) return {"", std::string("MCQ_DDS_UDP_ONLY must be 0 or 1, got '") + std::getenv("MCQ_DDS_UDP_ONLY") + "'"};
  if (*host && *udp) return {"", "MCQ_DDS_HOST_ONLY=1 and MCQ_DDS_UDP_ONLY=1 exclude each other"};
  if (*host) return {"mcq.participant.host_only", ""};
  if (*udp) return {"mcq.participant.udp_only", ""};
  return {"mcq.participant", ""};
}

// What a transport profile is, in words (machine.txt).
inline std::string transportsText(const std::string& profile) {
  if (profile == "mcq.participant.host_only") return "UDPv4 on loopback only (MCQ_DDS_HOST_ONLY=1)";
  if (profile == "mcq.participant.udp_only") return "UDPv4 (MCQ_DDS_UDP_ONLY=1)";
  return "UDPv4";
}

// $MCQ_DDS_PARTICIPANT_ID: the participant id (0..119; it picks the
// participant's ports on the host) instead of the first free one. A process
// started again in place of one that was killed takes another id than the
// dead one, so ports of its own (with shared memory, a new participant on the
// dead one's port was not heard by its peers; docs/restart.md). Unset or empty: nullopt (the first free id); -1 for a
// value that is not an integer in 0..119.
inline std::optional<int> participantIdFromEnv() {
  const char* env = std::getenv("MCQ_DDS_PARTICIPANT_ID");
  if (!env || !*env) return std::nullopt;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 119) return -1;
  return static_cast<int>(v);
}

}  // namespace mcq::dds
