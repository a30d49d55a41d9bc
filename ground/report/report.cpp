#include "report/report.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "report/run_files.hpp"
#include "report/script_runner.hpp"

#ifndef MCQ_REPORT_SCRIPT_DEFAULT
#define MCQ_REPORT_SCRIPT_DEFAULT "make_report.py"
#endif
#ifndef MCQ_WEB_DIR_DEFAULT
#define MCQ_WEB_DIR_DEFAULT ""
#endif

namespace mcq::ground {

namespace fs = std::filesystem;

namespace {

// Header and at least one data row.
bool checkTelemetry(const fs::path& csv, std::string& error) {
  std::error_code ec;
  if (!fs::is_regular_file(csv, ec)) {
    error = "no " + std::string(kTelemetryCsv) + " in the run directory (" + csv.string() + ")";
    return false;
  }
  std::ifstream f(csv);
  std::string header, row;
  if (!std::getline(f, header) || header.empty()) {
    error = csv.string() + " is empty (no header)";
    return false;
  }
  if (header.rfind("t_s", 0) != 0) {
    error = csv.string() + ": first column must be t_s, header is '" + header.substr(0, 60) + "'";
    return false;
  }
  while (std::getline(f, row))
    if (row.find_first_not_of(" \t\r") != std::string::npos) return true;
  error = csv.string() + " has a header but no rows (nothing was recorded)";
  return false;
}

}  // namespace

std::string reportScriptPath(const ReportConfig& c) {
  if (!c.script.empty()) return c.script;
  if (const char* env = std::getenv("MCQ_REPORT_SCRIPT"); env != nullptr && *env != '\0')
    return env;
  return MCQ_REPORT_SCRIPT_DEFAULT;
}

std::string reportWebDir(const ReportConfig& c) {
  if (!c.web_dir.empty()) return c.web_dir;
  if (const char* env = std::getenv("MCQ_WEB_DIR"); env != nullptr && *env != '\0') return env;
  return MCQ_WEB_DIR_DEFAULT;
}

bool reportToolsAvailable(const ReportConfig& c, std::string& why) {
  if (::access(c.python.c_str(), X_OK) != 0) {
    why = "python interpreter '" + c.python + "' not found or not executable";
    return false;
  }
  const std::string script = reportScriptPath(c);
  if (::access(script.c_str(), R_OK) != 0) {
    why = "report script '" + script + "' not found";
    return false;
  }
  if (runLogged({c.python, "-c", "import matplotlib"}, "/dev/null") != 0) {
    why = "matplotlib is not importable by " + c.python + " (install python3-matplotlib)";
    return false;
  }
  return true;
}

int buildReport(const std::string& run_dir, std::string& out_path, std::string& error) {
  return buildReport(run_dir, ReportConfig{}, out_path, error);
}

int buildReport(const std::string& run_dir, const ReportConfig& c, std::string& out_path,
                std::string& error) {
  out_path.clear();
  error.clear();
  std::error_code ec;
  const fs::path dir(run_dir);
  if (run_dir.empty() || !fs::is_directory(dir, ec)) {
    error = "run directory '" + run_dir + "' does not exist";
    return kReportBadInput;
  }
  if (!checkTelemetry(dir / kTelemetryCsv, error)) return kReportBadInput;
  std::string why;
  if (::access(c.python.c_str(), X_OK) != 0) {
    error = "cannot make the report: python interpreter '" + c.python + "' not found";
    return kReportNoTools;
  }
  const std::string script = reportScriptPath(c);
  if (::access(script.c_str(), R_OK) != 0) {
    error = "cannot make the report: script '" + script + "' not found";
    return kReportNoTools;
  }
  const std::string out = (dir / kReportHtml).string();
  const std::string log = (dir / "report.log").string();
  std::vector<std::string> args{c.python, script, run_dir, "--out", out, "--web-dir", reportWebDir(c)};
  if (!c.title.empty()) {
    args.push_back("--title");
    args.push_back(c.title);
  }
  const int rc = runLogged(args, log);
  if (rc == 0 && fs::is_regular_file(out, ec)) {
    out_path = out;
    return kReportOk;
  }
  std::string msg = lastNonEmptyLine(log);
  if (rc == 127) msg = "cannot start " + c.python;
  if (msg.empty()) msg = "make_report.py exited with code " + std::to_string(rc);
  error = msg + " (full output: " + log + ")";
  // The script exits 4 when matplotlib is missing (see make_report.py).
  return rc == 4 || rc == 127 ? kReportNoTools : kReportScriptFailed;
}

}  // namespace mcq::ground
