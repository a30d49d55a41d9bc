#pragma once
// Child processes for the mission runner: posix_spawn (no shell), stdout and
// stderr appended to a log file, extra environment variables, bounded waits
// and a polite stop (SIGTERM, then SIGKILL after a grace period).
// Process code: it reads the clock and polls.
#include <sys/types.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mcq::ground::app {

class ProcessError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SpawnSpec {
  std::string exe;                 // absolute path
  std::vector<std::string> args;   // without argv[0]
  std::string log_path;            // stdout+stderr appended here; empty: inherit
  std::vector<std::pair<std::string, std::string>> env;  // added to / replacing the parent's
};

// waitpid status -> exit code; killed by signal N -> 128 + N.
int exitCodeOf(int wait_status);

// The command line as one printable string (for logs and summary.txt).
std::string commandLine(const SpawnSpec& spec);

class Child {
 public:
  // Throws ProcessError naming the executable or the log file.
  static Child spawn(const SpawnSpec& spec);

  Child() = default;
  Child(Child&& other) noexcept;
  Child& operator=(Child&& other) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();  // stops a child still running (grace 2 s)

  pid_t pid() const { return pid_; }
  // Non-blocking: true while running.
  bool running();
  // nullopt while running (or never started).
  std::optional<int> exitCode() const { return exit_code_; }
  // Waits up to timeout_s; the exit code, or nullopt if still running.
  std::optional<int> waitFor(double timeout_s);
  // SIGTERM, wait up to grace_s, then SIGKILL; returns the exit code.
  int stop(double grace_s);
  // SIGKILL at once (no chance to clean up: a crash, as a test bench makes
  // one), waited for; returns the exit code (128 + 9).
  int kill();

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// Spawns, waits up to timeout_s (then stops it) and returns the exit code.
int runToEnd(const SpawnSpec& spec, double timeout_s);

// The first executable `name` in the folders of path_env (a $PATH value),
// "" if none.
std::string findOnPath(const std::string& name, const std::string& path_env);

}  // namespace mcq::ground::app
