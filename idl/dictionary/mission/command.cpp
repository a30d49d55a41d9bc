#include "mission/command.hpp"

#include <array>
#include <cctype>

namespace mcq::mission {

namespace {

constexpr std::array<const char*, 6> kCommandNames{"start", "pause", "resume",
                                                   "home",  "land",  "abort"};
constexpr std::array<const char*, 10> kPhaseNames{"idle",    "takeoff", "explore", "reposition",
                                                  "paused",  "homing",  "landing", "landed",
                                                  "aborted", "failsafe"};

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

}  // namespace

const char* toString(CommandKind kind) { return kCommandNames.at(static_cast<std::size_t>(kind)); }
const char* toString(Phase phase) { return kPhaseNames.at(static_cast<std::size_t>(phase)); }

std::optional<CommandKind> parseCommandKind(std::string_view name) {
  for (std::size_t i = 0; i < kCommandNames.size(); ++i)
    if (equalsIgnoreCase(name, kCommandNames[i])) return static_cast<CommandKind>(i);
  return std::nullopt;
}

std::optional<Phase> parsePhase(std::string_view name) {
  for (std::size_t i = 0; i < kPhaseNames.size(); ++i)
    if (equalsIgnoreCase(name, kPhaseNames[i])) return static_cast<Phase>(i);
  return std::nullopt;
}

bool isAirborne(Phase phase) {
  switch (phase) {
    case Phase::Idle:
    case Phase::Landed:
      return false;
    default:
      return true;  // Aborted counts: it is landing until the supervisor sees "landed".
  }
}

}  // namespace mcq::mission
