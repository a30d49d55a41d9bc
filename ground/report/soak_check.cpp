#include "report/soak_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report/csv_reader.hpp"

namespace mcq::ground {

namespace fs = std::filesystem;

namespace {

// Text a crashed or sanitized process leaves in its log.
constexpr const char* kCrashMarks[] = {"AddressSanitizer", "UndefinedBehaviorSanitizer", "ThreadSanitizer",
                                       "runtime error:",   "terminate called",           "Segmentation fault",
                                       "core dumped"};

std::vector<double> column(const CsvTable& t, const std::string& name, const std::string& file,
                           std::vector<std::string>& problems) {
  std::vector<double> out;
  const auto c = t.column(name);
  if (!c) {
    problems.push_back(file + " has no column " + name);
    return out;
  }
  for (const auto& r : t.rows) {
    char* end = nullptr;
    const double v = std::strtod(r[*c].c_str(), &end);
    if (end == r[*c].c_str() || !std::isfinite(v)) {
      problems.push_back(file + ": " + name + " '" + r[*c] + "' is not a number");
      return {};
    }
    out.push_back(v);
  }
  return out;
}

void checkSummary(const fs::path& dir, std::vector<std::string>& problems) {
  std::ifstream in(dir / "summary.txt");
  if (!in) {
    problems.push_back("no summary.txt (the run did not end)");
    return;
  }
  std::string line, verdict;
  while (std::getline(in, line)) {
    const auto colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon), value = line.substr(colon + 2);
    if (key == "verdict") verdict = value;
    if (key.rfind("exit_", 0) == 0 && value != "0" && value != "not run")
      problems.push_back(key.substr(5) + " exited " + value);
  }
  if (verdict.rfind("PASS", 0) != 0) problems.push_back("verdict: " + (verdict.empty() ? "none" : verdict));
}

void checkLogs(const fs::path& dir, std::vector<std::string>& problems) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "logs", ec)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      for (const char* mark : kCrashMarks)
        if (line.find(mark) != std::string::npos) {
          problems.push_back("logs/" + e.path().filename().string() + ":" + std::to_string(n) + ": " + mark);
          return;
        }
    }
  }
}

// Every on-board status up to the last recorded one is in the telemetry.
void checkTelemetry(const fs::path& dir, std::vector<std::string>& problems) {
  CsvTable telemetry, onboard;
  try {
    telemetry = readCsvFile((dir / "telemetry.csv").string());
    onboard = readCsvFile((dir / "flight" / "status_log.csv").string());
  } catch (const std::exception& e) {
    problems.push_back(e.what());
    return;
  }
  auto recorded = column(telemetry, "t_s", "telemetry.csv", problems);
  const auto kept = column(onboard, "t_s", "flight/status_log.csv", problems);
  if (recorded.empty()) {
    problems.push_back("telemetry.csv has no rows");
    return;
  }
  std::sort(recorded.begin(), recorded.end());
  const double last = recorded.back();
  std::size_t missing = 0;
  std::string first_missing;
  for (const double t : kept) {
    if (t > last + 1e-9) break;
    const auto it = std::lower_bound(recorded.begin(), recorded.end(), t - 1e-6);
    if (it == recorded.end() || std::abs(*it - t) > 1e-6) {
      if (missing++ == 0) {
        std::ostringstream s;
        s << t;
        first_missing = s.str();
      }
    }
  }
  if (missing > 0)
    problems.push_back(std::to_string(missing) + " of the flight's on-board statuses missing from telemetry.csv (the first at t_s " +
                       first_missing + ")");
}

}  // namespace

std::vector<std::string> soakProblems(const std::string& run_dir) {
  std::vector<std::string> problems;
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) return {"no run folder " + run_dir};
  checkSummary(dir, problems);
  checkTelemetry(dir, problems);
  checkLogs(dir, problems);
  return problems;
}

}  // namespace mcq::ground
