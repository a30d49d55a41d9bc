#pragma once
// Operator commands and mission phases, with their names (for the CLI, the
// logs and the CSV files). Order matches idl/mcq_mission.idl.
#include <optional>
#include <string_view>

namespace mcq::mission {

enum class CommandKind { Start, Pause, Resume, Home, Land, Abort };

enum class Phase {
  Idle,        // on the ground, waiting for a plan and a start
  TakeOff,     // climbing to the take-off height
  Explore,     // flying to directly accessible frontiers
  Reposition,  // global re-position to an indirectly accessible frontier
  Paused,      // holding position on operator request
  Homing,      // flying back to home
  Landing,     // descending (at home, or in place after a failsafe)
  Landed,      // mission over, on the ground
  Aborted,     // operator abort: land where it is, then stay down
  Failsafe     // estimate or scans lost: hold, land if it lasts
};

// Lower-case names: "start", "pause", ...; "idle", "takeoff", "explore", ...
const char* toString(CommandKind kind);
const char* toString(Phase phase);

// Case-insensitive; std::nullopt for an unknown name.
std::optional<CommandKind> parseCommandKind(std::string_view name);
std::optional<Phase> parsePhase(std::string_view name);

// True while the vehicle is (or may be) in the air.
bool isAirborne(Phase phase);

}  // namespace mcq::mission
