#pragma once
// The one exit-code convention of every mcq tool (README, "Exit codes").
namespace mcq::tool {

enum ExitCode : int {
  kExitOk = 0,              // done; every check held
  kExitCheckFailed = 1,     // ran to the end, and a check it makes failed (a plan is invalid, a verdict failed, a command was refused)
  kExitBadInput = 2,        // usage or bad input: unknown option, missing or unreadable file, invalid value
  kExitRuntimeFailure = 3,  // could not do the job: no answer in time, a process died, a write failed
};

}  // namespace mcq::tool

#include <stdexcept>

namespace mcq::tool {

// Thrown for input a tool cannot use (an option's value, a file it names);
// the tool prints what() and exits kExitBadInput.
class BadInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mcq::tool
