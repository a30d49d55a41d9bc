#include "app/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <map>
#include <sstream>
#include <thread>

extern char** environ;

namespace mcq::ground::app {

int exitCodeOf(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string commandLine(const SpawnSpec& spec) {
  std::string s;
  for (const auto& [k, v] : spec.env) s += k + "=" + v + " ";
  s += spec.exe;
  for (const auto& a : spec.args) {
    const bool plain = !a.empty() && a.find_first_of(" \t\"'\\$") == std::string::npos;
    s += " " + (plain ? a : "'" + a + "'");
  }
  return s;
}

Child Child::spawn(const SpawnSpec& spec) {
  if (::access(spec.exe.c_str(), X_OK) != 0)
    throw ProcessError("cannot run " + spec.exe + ": " + std::strerror(errno));

  std::vector<std::string> argv_s{spec.exe};
  argv_s.insert(argv_s.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::map<std::string, std::string> env_map;
  for (char** e = environ; e && *e; ++e) {
    const std::string kv = *e;
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env_map[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : spec.env) env_map[k] = v;
  std::vector<std::string> env_s;
  for (const auto& [k, v] : env_map) env_s.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  int log_fd = -1;
  if (!spec.log_path.empty()) {
    log_fd = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      posix_spawn_file_actions_destroy(&actions);
      throw ProcessError("cannot open log file " + spec.log_path + ": " + std::strerror(errno));
    }
    // Several processes may share one log (logs/ground.log): say who speaks.
    const std::string header = "==> " + commandLine(spec) + "\n";
    if (::write(log_fd, header.data(), header.size()) < 0) { /* a log header is best effort */ }
    posix_spawn_file_actions_adddup2(&actions, log_fd, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  }
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);

  Child child;
  const int rc = ::posix_spawn(&child.pid_, spec.exe.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (log_fd >= 0) ::close(log_fd);
  if (rc != 0) {
    child.pid_ = -1;
    throw ProcessError("cannot start " + spec.exe + ": " + std::strerror(rc));
  }
  return child;
}

Child::Child(Child&& o) noexcept : pid_(o.pid_), exit_code_(o.exit_code_) { o.pid_ = -1; }

Child& Child::operator=(Child&& o) noexcept {
  if (this != &o) {
    if (pid_ > 0 && !exit_code_) stop(2.0);
    pid_ = o.pid_;
    exit_code_ = o.exit_code_;
    o.pid_ = -1;
  }
  return *this;
}

Child::~Child() {
  if (pid_ > 0 && !exit_code_) stop(2.0);
}

bool Child::running() {
  if (pid_ <= 0 || exit_code_) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exit_code_ = exitCodeOf(status);
    return false;
  }
  if (r < 0) {  // not our child any more (should not happen)
    exit_code_ = -1;
    return false;
  }
  return true;
}

std::optional<int> Child::waitFor(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::microseconds(static_cast<long long>(timeout_s * 1e6));
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return exit_code_;
}

int Child::stop(double grace_s) {
  if (!running()) return exit_code_.value_or(-1);
  ::kill(pid_, SIGTERM);
  if (auto code = waitFor(grace_s)) return *code;
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  exit_code_ = exitCodeOf(status);
  return *exit_code_;
}

int Child::kill() {
  if (!running()) return exit_code_.value_or(-1);
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  exit_code_ = exitCodeOf(status);
  return *exit_code_;
}

int runToEnd(const SpawnSpec& spec, double timeout_s) {
  Child c = Child::spawn(spec);
  if (auto code = c.waitFor(timeout_s)) return *code;
  return c.stop(2.0);
}

std::string findOnPath(const std::string& name, const std::string& path_env) {
  std::stringstream dirs(path_env);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const std::string exe = dir + "/" + name;
    if (::access(exe.c_str(), X_OK) == 0) return exe;
  }
  return "";
}

}  // namespace mcq::ground::app
