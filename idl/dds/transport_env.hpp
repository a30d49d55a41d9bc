#pragma once
// $MCQ_DDS_HOST_ONLY, read the same way by the participants (dds/node.cpp:
// profile mcq.participant.host_only, shared memory only) and by the scenario
// runner that records it in machine.txt. Header-only, no Fast DDS.
#include <cstdlib>
#include <optional>
#include <string>

namespace mcq::dds {

// true for "1", false when unset, empty or "0", nullopt for any other value.
inline std::optional<bool> hostOnlyTransportsFromEnv() {
  const char* env = std::getenv("MCQ_DDS_HOST_ONLY");
  if (!env || !*env || std::string(env) == "0") return false;
  if (std::string(env) == "1") return true;
  return std::nullopt;
}

// $MCQ_DDS_PARTICIPANT_ID: the participant id (0..119; it picks the
// participant's ports on the host) instead of the first free one. A process
// started again in place of one that was killed takes another id than the
// dead one: its peers still hold the dead participant's shared-memory port
// open, and a new participant on the same port was not heard by them
// (docs/restart.md). Unset or empty: nullopt (the first free id); -1 for a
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
