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
#include <iterator>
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
// One CSV line into fields (quotes, doubled quotes; no line breaks in fields).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f(1);
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      f.back() += '"';
      ++i;
    } else if (c == '"') {
      q = !q;
    } else if (c == ',' && !q) {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}
std::vector<std::vector<std::string>> rows(const std::string& path) {
  std::vector<std::vector<std::string>> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) out.push_back(fields(line));
  return out;
}

// A scenario that cuts the ground link: the ground's record is still
// complete. telemetry.csv is every status of the flight's own status_log.csv
// (from the first that is not idle to the mission's end, a repeated reading
// once), and the flight rows of events.csv are the flight's events.csv, in
// order, up to at least mission_end. Returns the problem, or "".
std::string incompleteRecord(const std::string& out) {
  const auto sent = rows(out + "/flight/status_log.csv"), got = rows(out + "/telemetry.csv");
  if (sent.size() < 2 || got.size() < 2) return "no status_log.csv or telemetry.csv rows";
  std::vector<std::vector<std::string>> expect;
  bool airborne = false;
  for (std::size_t i = 1; i < sent.size(); ++i) {
    const auto& r = sent[i];
    if (r.size() < 9) return "status_log.csv row " + std::to_string(i) + " is short";
    const std::vector<std::string> key{r[1], r[2], r[4], r[5], r[6], r[7], r[8]};
    if (expect.empty() && key[1] == "idle") continue;
    if (!expect.empty() && expect.back() == key) continue;
    expect.push_back(key);
    if (key[1] != "idle" && key[1] != "landed") airborne = true;
    if ((airborne && key[1] == "landed") || key[1] == "aborted") break;
  }
  const auto& h = got[0];
  std::vector<std::size_t> col;
  for (const char* n : {"t_s", "phase", "x_m", "y_m", "z_m", "battery_soc", "explored_volume_m3"}) {
    std::size_t k = 0;
    while (k < h.size() && h[k] != n) ++k;
    if (k == h.size()) return std::string("telemetry.csv has no column ") + n;
    col.push_back(k);
  }
  if (got.size() - 1 != expect.size())
    return "telemetry.csv has " + std::to_string(got.size() - 1) + " rows, the flight sent " +
           std::to_string(expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    std::vector<std::string> key;
    for (auto k : col) key.push_back(k < got[i + 1].size() ? got[i + 1][k] : "");
    if (key != expect[i]) return "telemetry.csv row " + std::to_string(i + 1) + " is not the flight's status";
  }
  const auto own = rows(out + "/flight/events.csv"), rec = rows(out + "/events.csv");
  std::vector<std::string> logged, recorded;
  std::size_t end = 0;
  for (std::size_t i = 1; i < own.size(); ++i) {
    if (own[i].size() < 3) continue;
    logged.push_back(own[i][1] + ": " + own[i][2]);
    if (own[i][1] == "mission_end" && end == 0) end = logged.size();
  }
  for (std::size_t i = 1; i < rec.size(); ++i)
    if (rec[i].size() >= 5 && rec[i][1] == "flight") recorded.push_back(rec[i][3] + ": " + rec[i][4]);
  if (end == 0) return "no mission_end in flight/events.csv";
  if (recorded.size() < end || recorded.size() > logged.size())
    return "events.csv has " + std::to_string(recorded.size()) + " flight events, the flight logged " +
           std::to_string(logged.size()) + " (mission_end is its " + std::to_string(end) + ")";
  for (std::size_t i = 0; i < recorded.size(); ++i)
    if (recorded[i] != logged[i]) return "flight event " + std::to_string(i + 1) + " differs: " + recorded[i];
  return "";
}
// A scenario that restarts the flight: its statuses are numbered on across
// the restart (1, 2, ... in status_log.csv, each once: a restarted flight
// that numbered from 1 again would repeat seqs, and the ground would drop
// its statuses as duplicates), and its own record shows the restart.
std::string brokenNumbering(const std::string& out) {
  const auto sent = rows(out + "/flight/status_log.csv");
  if (sent.size() < 2) return "no status_log.csv rows";
  for (std::size_t i = 1; i < sent.size(); ++i)
    if (sent[i].empty() || sent[i][0] != std::to_string(i))
      return "status_log.csv row " + std::to_string(i) + " has seq " + (sent[i].empty() ? "" : sent[i][0]);
  const auto ev = rows(out + "/flight/event_log.csv");
  for (std::size_t i = 1; i < ev.size(); ++i)
    if (ev[i].empty() || ev[i][0] != std::to_string(i))
      return "event_log.csv row " + std::to_string(i) + " has seq " + (ev[i].empty() ? "" : ev[i][0]);
  std::ifstream flog(out + "/logs/flight.log");
  const std::string text((std::istreambuf_iterator<char>(flog)), std::istreambuf_iterator<char>());
  if (text.find("--recover") == std::string::npos) return "logs/flight.log shows no restart with --recover";
  return "";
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
  // A scenario that cuts the ground link or restarts the flight: nothing of
  // the record is lost.
  std::ifstream sc(scenario);
  const std::string text((std::istreambuf_iterator<char>(sc)), std::istreambuf_iterator<char>());
  if (rc == 0 && text.find("\nflight_restart:") != std::string::npos) {
    if (const std::string why = brokenNumbering(out); !why.empty()) {
      std::cout << "the restarted flight's record is not numbered on: " << why << "\n";
      return 3;
    }
    std::cout << "the flight's statuses and events are numbered on across the restart, each seq once\n";
  }
  if (rc == 0 && (text.find("\nground_link:") != std::string::npos ||
                  text.find("\nflight_restart:") != std::string::npos)) {
    if (const std::string why = incompleteRecord(out); !why.empty()) {
      std::cout << "the ground's record is not complete: " << why << "\n";
      return 3;
    }
    std::cout << "every status and flight event is in telemetry.csv and events.csv, once and in order\n";
  }
  return rc;
}
