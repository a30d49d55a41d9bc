#pragma once
// What a ground-station operation ends with: the process exit code and the
// sentence printed for the operator. Exit codes are part of the CLI contract
// (docs/ground-station.md).
#include <string>

namespace mcq::ground::app {

enum ExitCode : int {
  kExitOk = 0,          // done / accepted
  kExitRejected = 1,    // invalid input, or the flight said no (reason printed)
  kExitNoAnswer = 2,    // nobody answered within the timeout
  kExitTimeout = 3,     // record --until-end: the mission did not end in time
};

struct Outcome {
  int exit_code = kExitOk;
  std::string message;  // one line, in words
};

}  // namespace mcq::ground::app
