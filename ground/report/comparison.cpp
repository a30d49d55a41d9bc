#include "report/comparison.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "report/configuration_stats.hpp"
#include "report/csv_reader.hpp"
#include "report/script_runner.hpp"

#ifndef MCQ_COMPARISON_SCRIPT_DEFAULT
#define MCQ_COMPARISON_SCRIPT_DEFAULT "make_comparison.py"
#endif

namespace mcq::ground {

namespace fs = std::filesystem;

RunSpec parseRunSpec(const std::string& text) {
  RunSpec s;
  const auto eq = text.find('=');
  // A path may itself hold '=': only a label before the first '/' counts.
  if (eq != std::string::npos && text.find('/') > eq) {
    s.label = text.substr(0, eq);
    s.path = text.substr(eq + 1);
    if (s.label.empty()) throw std::runtime_error("run '" + text + "': empty label before '='");
  } else {
    s.path = text;
  }
  if (s.path.empty()) throw std::runtime_error("run '" + text + "': no path");
  if (s.label.find_first_of(",\n\"") != std::string::npos)
    throw std::runtime_error("run label '" + s.label + "' holds a comma, quote or line break");
  return s;
}

namespace {

std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string opt(const std::optional<double>& v, int digits) { return v ? num(*v, digits) : "nan"; }
std::string optMd(const std::optional<double>& v, int digits) { return v ? num(*v, digits) : "n/a"; }

std::string defaultLabel(const std::string& path) {
  fs::path p = fs::path(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  std::string name = p.filename().string();
  if (p.has_extension() && fs::is_regular_file(p)) name = p.stem().string();
  for (char& c : name)
    if (c == ',' || c == '"' || c == '\n') c = '_';
  return name.empty() ? "run" : name;
}

}  // namespace

std::string metricsCsv(const std::vector<RunMetrics>& runs) {
  std::ostringstream o;
  o << "label,samples,duration_s,exploring_s,explored_final_m3,explored_at_600s_m3,explored_at_900s_m3,"
       "explored_rate_m3_s,max_distance_from_base_m,path_length_m,forward_mean_m_s,forward_std_m_s,"
       "forward_median_m_s,forward_p05_m_s,forward_p95_m_s,forward_max_m_s,near_hover_frac,accel_mean_m_s2,"
       "accel_std_m_s2,accel_median_m_s2,low_accel_frac,energy_used_J,energy_per_m3_J,repositions,"
       "fwd_accel_mean_m_s2,fwd_accel_std_m_s2,fwd_accel_p05_m_s2,fwd_accel_p95_m_s2,fwd_accel_near_zero_frac,"
       "yaw_total_rad,yaw_time_frac,yaw_energy_frac,source\n";
  for (const auto& m : runs) {
    o << m.label << ',' << m.samples << ',' << num(m.duration_s, 2) << ',' << num(m.exploring_s, 2) << ','
      << opt(m.explored_final_m3, 1) << ',' << opt(m.explored_at_600s_m3, 1) << ','
      << opt(m.explored_at_900s_m3, 1) << ',' << opt(m.explored_per_exploring_s, 3) << ','
      << num(m.max_distance_m, 2) << ',' << num(m.path_length_m, 2) << ',' << num(m.forward.mean, 4) << ','
      << num(m.forward.stddev, 4) << ',' << num(m.forward.median, 4) << ',' << num(m.forward.p05, 4) << ','
      << num(m.forward.p95, 4) << ',' << num(m.forward.max, 4) << ',' << num(m.near_hover_frac, 4) << ','
      << num(m.accel.mean, 4) << ',' << num(m.accel.stddev, 4) << ',' << num(m.accel.median, 4) << ','
      << num(m.low_accel_frac, 4) << ',' << opt(m.energy_used_J, 0) << ',' << opt(m.energy_per_m3_J, 2) << ','
      << opt(m.repositions, 0) << ',' << num(m.fwd_accel.mean, 4) << ',' << num(m.fwd_accel.stddev, 4) << ','
      << num(m.fwd_accel.p05, 4) << ',' << num(m.fwd_accel.p95, 4) << ',' << num(m.fwd_accel_near_zero_frac, 4)
      << ',' << opt(m.yaw_total_rad, 3) << ',' << opt(m.yaw_time_frac, 4) << ',' << opt(m.yaw_energy_frac, 4)
      << ",\"" << m.source << "\"\n";
  }
  return o.str();
}

std::string metricsMarkdown(const std::vector<RunMetrics>& runs, const std::vector<RunSeries>& series) {
  std::ostringstream o;
  o << "| run | mission [s] | exploring [s] | explored [m^3] | at 10 min | at 15 min | max distance from base [m] "
       "| path [m] | v_fwd mean +- std [m/s] | v_fwd p95 | near hover | accel mean [m/s^2] | |a| < 0.1 "
       "| energy [kJ] | J per m^3 | re-positions |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : runs) {
    o << "| " << m.label << " | " << num(m.duration_s, 1) << " | " << num(m.exploring_s, 1) << " | "
      << optMd(m.explored_final_m3, 0) << " | " << optMd(m.explored_at_600s_m3, 0) << " | "
      << optMd(m.explored_at_900s_m3, 0) << " | " << num(m.max_distance_m, 1) << " | " << num(m.path_length_m, 1)
      << " | " << num(m.forward.mean, 2) << " +- " << num(m.forward.stddev, 2) << " | " << num(m.forward.p95, 2)
      << " | " << num(100.0 * m.near_hover_frac, 1) << " % | " << num(m.accel.mean, 3) << " | "
      << num(100.0 * m.low_accel_frac, 1) << " % | "
      << (m.energy_used_J ? num(*m.energy_used_J / 1000.0, 1) : std::string("n/a")) << " | "
      << optMd(m.energy_per_m3_J, 1) << " | " << optMd(m.repositions, 0) << " |\n";
  }
  if (series.empty()) return o.str();
  o << "\nStatistics of v_fwd and acceleration are over the samples taken while exploring "
       "(phase explore or reposition); near hover means |v_fwd| < 0.1 m/s. Sources:\n\n";
  for (const auto& s : series) {
    o << "- " << s.label << ": `" << s.source << "`";
    for (const auto& n : s.notes) o << "; " << n;
    o << "\n";
  }
  return o.str();
}

std::string seriesCsv(const RunSeries& s) {
  std::ostringstream o;
  o.precision(9);
  o << "t_s,exploring,x_m,y_m,z_m,forward_speed_m_s,accel_m_s2,explored_volume_m3,distance_from_base_m,"
       "energy_used_J,fwd_accel_m_s2,yaw_rate_rad_s\n";
  // A column the run does not record (an empty series) is written as nan.
  auto at = [](const std::vector<double>& v, std::size_t i) {
    return i < v.size() ? v[i] : std::numeric_limits<double>::quiet_NaN();
  };
  for (std::size_t i = 0; i < s.t_s.size(); ++i)
    o << s.t_s[i] << ',' << (s.exploring[i] ? 1 : 0) << ',' << at(s.x_m, i) << ',' << at(s.y_m, i) << ','
      << at(s.z_m, i) << ',' << at(s.forward_m_s, i) << ',' << at(s.accel_m_s2, i) << ',' << at(s.explored_m3, i)
      << ',' << at(s.distance_m, i) << ',' << at(s.energy_J, i) << ',' << at(s.fwd_accel_m_s2, i) << ','
      << at(s.yaw_rate_rad_s, i) << '\n';
  return o.str();
}

std::string comparisonScriptPath() {
  if (const char* env = std::getenv("MCQ_COMPARISON_SCRIPT"); env != nullptr && *env != '\0') return env;
  return MCQ_COMPARISON_SCRIPT_DEFAULT;
}

ComparisonResult buildComparison(const std::vector<RunSpec>& runs, const std::string& out_dir,
                                 const ReportConfig& config) {
  if (runs.empty()) throw std::runtime_error("no runs to compare");
  std::vector<RunSeries> series;
  std::set<std::string> labels;
  for (const auto& spec : runs) {
    const std::string label = spec.label.empty() ? defaultLabel(spec.path) : spec.label;
    if (!labels.insert(label).second)
      throw std::runtime_error("two runs are labelled '" + label + "': give LABEL=PATH");
    series.push_back(loadRun(spec.path, label));
  }
  ComparisonResult res;
  for (const auto& s : series) res.metrics.push_back(computeRunMetrics(s));

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir, ec)) throw std::runtime_error("cannot create output directory '" + out_dir + "'");
  const fs::path dir(out_dir);
  res.csv_path = (dir / "comparison.csv").string();
  res.markdown_path = (dir / "comparison.md").string();
  {
    std::ofstream f(res.csv_path);
    f << metricsCsv(res.metrics);
    if (!f) throw std::runtime_error("cannot write " + res.csv_path);
  }
  std::vector<std::string> configuration_of_run;
  for (std::size_t i = 0; i < runs.size(); ++i)
    configuration_of_run.push_back(runs[i].configuration.empty() ? series[i].label : runs[i].configuration);
  const auto stats = configurationStats(readCsvFile(res.csv_path), configuration_of_run);
  const bool grouped = groupsRuns(stats);
  {
    std::ofstream f(res.markdown_path);
    f << metricsMarkdown(res.metrics, series);
    if (grouped)
      f << "\n## Per configuration (mean ± sample standard deviation over its runs)\n\n"
        << configurationsMarkdown(stats);
    if (!f) throw std::runtime_error("cannot write " + res.markdown_path);
  }
  if (grouped) {
    res.configurations_csv_path = (dir / "configurations.csv").string();
    std::ofstream f(res.configurations_csv_path);
    f << configurationsCsv(stats);
    if (!f) throw std::runtime_error("cannot write " + res.configurations_csv_path);
  }

  const std::string script = comparisonScriptPath();
  if (::access(config.python.c_str(), X_OK) != 0) {
    res.figures_error = "python interpreter '" + config.python + "' not found";
    return res;
  }
  if (::access(script.c_str(), R_OK) != 0) {
    res.figures_error = "comparison script '" + script + "' not found";
    return res;
  }
  const std::string html = (dir / "comparison.html").string();
  const std::string log = (dir / "comparison.log").string();
  std::vector<std::string> args{config.python, script, "--out", html, "--metrics", res.csv_path};
  if (grouped) {
    args.push_back("--configurations");
    args.push_back(res.configurations_csv_path);
  }
  if (!config.title.empty()) {
    args.push_back("--title");
    args.push_back(config.title);
  }
  // The figures are drawn from the series as loaded here (mission start,
  // derived columns), so the script and the table cannot disagree.
  fs::create_directories(dir / "series", ec);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const std::string path = (dir / "series" / ("run" + std::to_string(i + 1) + ".csv")).string();
    std::ofstream f(path);
    f << seriesCsv(series[i]);
    if (!f) throw std::runtime_error("cannot write " + path);
    args.push_back("--run");
    args.push_back(series[i].label);
    args.push_back(path);
  }
  const int rc = runLogged(args, log);
  if (rc == 0 && fs::is_regular_file(html, ec)) {
    res.html_path = html;
  } else {
    std::string msg = lastNonEmptyLine(log);
    if (msg.empty()) msg = "make_comparison.py exited with code " + std::to_string(rc);
    res.figures_error = msg + " (full output: " + log + ")";
  }
  return res;
}

}  // namespace mcq::ground
