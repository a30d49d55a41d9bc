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

}  // namespace mcq::dds
