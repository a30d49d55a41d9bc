// One hardware-in-the-loop style test case for ctest: reserves a DDS domain no
// concurrently running test uses, flies the scenario with mcq_scenario (real
// processes over Fast DDS), prints the verdict, and returns mcq_scenario's
// exit code (0 only if every expectation of the scenario held).
//   run_scenario_case BIN_DIR SCENARIO.yaml OUT_DIR
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "../integration/test_domain.hpp"

namespace {
// A tuning file without its comment lines.
std::string tuningBody(const std::string& path) {
  std::ifstream in(path);
  std::string line, body;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') body += line + "\n";
  return body;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: run_scenario_case BIN_DIR SCENARIO.yaml OUT_DIR\n");
    return 2;
  }
  const std::string bin = argv[1], scenario = argv[2], out = argv[3];
  std::error_code ec;
  std::filesystem::remove_all(out, ec);  // a fresh run directory every time
  const int domain = mcq::testing::reserveTestDomain(1, 99);
  const std::string exe = bin + "/mcq_scenario";
  std::vector<std::string> args{exe, scenario, "--out", out, "--domain", std::to_string(domain), "--bin-dir", bin};
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    std::perror("fork");
    return 2;
  }
  if (pid == 0) {
    ::execv(exe.c_str(), cargs.data());
    std::perror(("cannot run " + exe).c_str());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream verdict(out + "/verdict.txt");
  if (verdict) std::cout << "verdict.txt:\n" << verdict.rdbuf();
  else std::cout << "no verdict.txt in " << out << "\n";
  std::cout << "mcq_scenario exit code " << rc << " (run dir " << out << ")\n";
  // A scenario with a flight_config: the flight must have flown the tuning
  // that its own check printed before the run (inputs/), as it records it.
  const std::string checked = out + "/inputs/flight-tuning-effective.yaml";
  if (rc == 0 && std::filesystem::exists(checked)) {
    const std::string want = tuningBody(checked), flown = tuningBody(out + "/flight/tuning.yaml");
    if (want.empty() || want != flown) {
      std::cout << "the flight's tuning.yaml differs from " << checked << ":\n" << flown << "\n";
      return 3;
    }
    std::cout << "flight flew the scenario's flight_config (flight/tuning.yaml)\n";
  }
  return rc;
}
