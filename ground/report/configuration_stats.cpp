#include "report/configuration_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mcq::ground {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finiteNumber(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(out);
}

FigureStats statsOf(const std::string& name, const std::vector<double>& v) {
  FigureStats f;
  f.name = name;
  f.n = v.size();
  if (v.empty()) {
    f.mean = f.stddev = f.min = f.max = kNaN;
    return f;
  }
  double sum = 0.0;
  f.min = f.max = v.front();
  for (double x : v) {
    sum += x;
    f.min = std::min(f.min, x);
    f.max = std::max(f.max, x);
  }
  f.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - f.mean) * (x - f.mean);
  f.stddev = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return f;
}

std::string num(double v, int digits = 6) {
  if (!std::isfinite(v)) return "nan";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace

std::vector<ConfigurationStats> configurationStats(const CsvTable& t, const std::vector<std::string>& of_row) {
  if (of_row.size() != t.rows.size())
    throw std::invalid_argument("configurationStats: " + std::to_string(of_row.size()) + " configurations for " +
                                std::to_string(t.rows.size()) + " rows");
  const auto label = t.column("label");
  std::vector<ConfigurationStats> out;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    auto [it, fresh] = index.emplace(of_row[r], out.size());
    if (fresh) {
      out.push_back({of_row[r], {}, {}});
      members.emplace_back();
    }
    out[it->second].runs.push_back(label ? t.rows[r][*label] : std::to_string(r));
    members[it->second].push_back(r);
  }
  for (std::size_t c = 0; c < out.size(); ++c)
    for (std::size_t col = 0; col < t.header.size(); ++col) {
      if (t.header[col] == "label" || t.header[col] == "source") continue;
      std::vector<double> v;
      for (std::size_t r : members[c]) {
        double x = 0.0;
        if (col < t.rows[r].size() && finiteNumber(t.rows[r][col], x)) v.push_back(x);
      }
      out[c].figures.push_back(statsOf(t.header[col], v));
    }
  return out;
}

std::string configurationsCsv(const std::vector<ConfigurationStats>& stats) {
  std::ostringstream o;
  o << "configuration,runs";
  if (!stats.empty())
    for (const auto& f : stats.front().figures)
      o << ',' << f.name << "_mean," << f.name << "_std," << f.name << "_n," << f.name << "_min," << f.name << "_max";
  o << '\n';
  for (const auto& s : stats) {
    o << s.configuration << ',' << s.runs.size();
    for (const auto& f : s.figures)
      o << ',' << num(f.mean, 9) << ',' << num(f.stddev, 9) << ',' << f.n << ',' << num(f.min, 9) << ','
        << num(f.max, 9);
    o << '\n';
  }
  return o.str();
}

std::string configurationsMarkdown(const std::vector<ConfigurationStats>& stats) {
  // The paper's headline figures; the CSV has every one.
  static const char* const kShown[] = {"explored_final_m3",  "explored_at_600s_m3", "explored_at_900s_m3",
                                       "forward_mean_m_s",   "near_hover_frac",     "max_distance_from_base_m",
                                       "energy_per_m3_J",    "yaw_energy_frac",     "repositions"};
  std::ostringstream o;
  o << "| configuration | runs |";
  for (const char* c : kShown) o << ' ' << c << " |";
  o << "\n|---|---|";
  for (std::size_t i = 0; i < std::size(kShown); ++i) o << "---|";
  o << '\n';
  for (const auto& s : stats) {
    o << "| " << s.configuration << " | " << s.runs.size() << " |";
    for (const char* c : kShown) {
      const FigureStats* f = nullptr;
      for (const auto& x : s.figures)
        if (x.name == c) f = &x;
      if (!f || f->n == 0)
        o << " n/a |";
      else
        o << ' ' << num(f->mean, 4) << " ± " << num(f->stddev, 3)
          << (f->n < s.runs.size() ? " (n " + std::to_string(f->n) + ")" : std::string()) << " |";
    }
    o << '\n';
  }
  return o.str();
}

bool groupsRuns(const std::vector<ConfigurationStats>& stats) {
  for (const auto& s : stats)
    if (s.runs.size() > 1) return true;
  return false;
}

}  // namespace mcq::ground
