#pragma once
// What a ground-station operation ends with: the process exit code and the
// sentence printed for the operator. The codes are the tools' one convention
// (tool/exit_codes.hpp; docs/ground-station.md lists them per command).
#include <string>

#include "tool/exit_codes.hpp"

namespace mcq::ground::app {

inline constexpr int kExitOk = tool::kExitOk;
inline constexpr int kExitRejected = tool::kExitCheckFailed;   // a check said no: the plan is invalid, the flight refused
inline constexpr int kExitBadInput = tool::kExitBadInput;      // a file named on the command line is unreadable or invalid
inline constexpr int kExitNoAnswer = tool::kExitRuntimeFailure;  // nobody answered within the timeout
inline constexpr int kExitTimeout = tool::kExitRuntimeFailure;   // record --until-end: the mission did not end in time
inline constexpr int kExitFailed = tool::kExitRuntimeFailure;    // a DDS write, a transfer or a file write failed

struct Outcome {
  int exit_code = kExitOk;
  std::string message;  // one line, in words
};

}  // namespace mcq::ground::app
