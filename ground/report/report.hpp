#pragma once
// The mission report of a run directory: report.html with PNG figures drawn
// by ground/report/make_report.py (python3 + matplotlib), started with
// posix_spawn (no shell). Reads telemetry.csv (required), events.csv and
// map_points.csv / map.xyz (optional); see run_files.hpp for the columns.
#include <string>

namespace mcq::ground {

struct ReportConfig {
  // Debian's interpreter: it is the one with python3-matplotlib.
  std::string python = "/usr/bin/python3";
  // Empty: $MCQ_REPORT_SCRIPT if set, else make_report.py of the source tree.
  std::string script;
  std::string title;  // empty: "MCQ mission report: <run dir name>"
  // Where three.js is (node_modules of ground/report/web, installed by the
  // build). Empty: $MCQ_WEB_DIR if set, else the build tree's. A folder
  // without it gives a report without the 3-D view, saying so.
  std::string web_dir;
};

// The folder of three.js the report inlines (ReportConfig::web_dir's rule).
std::string reportWebDir(const ReportConfig& c);

enum ReportStatus : int {
  kReportOk = 0,
  kReportBadInput = 1,     // run dir / telemetry.csv missing, empty or unreadable
  kReportNoTools = 2,      // python3 or matplotlib or the script missing
  kReportScriptFailed = 3  // the script ran and reported an error
};

// Returns a ReportStatus; on success out_path is <run_dir>/report.html, else
// error is one clear sentence (the script's own message, never a traceback).
// The script's full output is kept in <run_dir>/report.log.
int buildReport(const std::string& run_dir, std::string& out_path, std::string& error);
int buildReport(const std::string& run_dir, const ReportConfig& config, std::string& out_path,
                std::string& error);

// True if python, matplotlib and the script are there; else why not.
bool reportToolsAvailable(const ReportConfig& config, std::string& why);

// The script path buildReport would use.
std::string reportScriptPath(const ReportConfig& config);

}  // namespace mcq::ground
