#pragma once
// Starts the report's drawing scripts (python3 + matplotlib) with posix_spawn,
// no shell: arguments are passed as they are, whatever they contain.
#include <string>
#include <vector>

namespace mcq::ground {

// Runs argv[0] with argv, stdin from /dev/null, stdout and stderr into
// log_path (created or truncated). Returns the exit code, 127 if it could not
// be started, 128 + signal if it was killed.
int runLogged(const std::vector<std::string>& argv, const std::string& log_path);

// The last line of the file holding more than blanks ("" if none): the
// scripts end with a one-line error.
std::string lastNonEmptyLine(const std::string& path);

}  // namespace mcq::ground
