#include "plan/trajectory_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "mission/validate.hpp"

namespace mcq::ground::detail {

namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
const char* const kKinds[] = {"points", "csv", "hover", "step", "figure_eight"};

int lineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? -1 : m.line + 1;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Expands pieces one after the other: each starts where and when the previous
// one ended (the cursor), the first at t = 0 at the hover point.
class Expander {
 public:
  Expander(mission::MissionPlan& plan, std::vector<PointOrigin>& origins, Report& report)
      : out_(plan.trajectory), origins_(origins), report_(report) {}

  // Room for n more points? Otherwise one issue naming the piece.
  bool room(std::size_t n, const std::string& field, int line) {
    if (out_.size() + n <= mission::kMaxTrajectoryPoints) return true;
    report_.add(field, "expands to " + std::to_string(out_.size() + n) + " trajectory points, above the limit of " +
                           std::to_string(mission::kMaxTrajectoryPoints),
                line);
    return false;
  }

  // Appends a point unless it repeats the last one exactly.
  void emit(double t, const Eigen::Vector3d& p, bool has_yaw, double yaw, const PointOrigin& o) {
    if (!out_.empty()) {
      const auto& b = out_.back();
      if (b.t_s == t && b.p_H == p && b.has_yaw == has_yaw && (!has_yaw || b.yaw_rad == yaw)) return;
    }
    out_.push_back({t, p, has_yaw, yaw});
    origins_.push_back(o);
  }
  // Explicit points are kept as written, repeats included (each has its line).
  void emitAlways(double t, const Eigen::Vector3d& p, bool has_yaw, double yaw, const PointOrigin& o) {
    out_.push_back({t, p, has_yaw, yaw});
    origins_.push_back(o);
  }
  std::size_t size() const { return out_.size(); }
  void advanceTo(double t, const Eigen::Vector3d& p) {
    t_ = t;
    p_ = p;
  }
  double t() const { return t_; }
  const Eigen::Vector3d& p() const { return p_; }

 private:
  std::vector<mission::TrajectoryPoint>& out_;
  std::vector<PointOrigin>& origins_;
  Report& report_;
  double t_ = 0.0;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
};

// A number read with the field's checks; false (and an issue) if bad.
bool positive(MapReader& m, const char* key, double& v, const std::string& prefix, Report& r, bool required) {
  const std::size_t before = r.issues.size();
  const bool present = m.has(key);
  m.number(key, v, required);
  if (r.issues.size() != before) return false;
  if (!present) return !required;
  if (!std::isfinite(v) || v <= 0.0 || v > mission::kMaxTimeBudget_s) {
    const auto it = r.lines.find(prefix + "." + key);
    r.add(prefix + "." + key, "must be in (0, " + num(mission::kMaxTimeBudget_s) + "] s, got " + num(v),
          it != r.lines.end() ? it->second : m.line());
    return false;
  }
  return true;
}

// yaw_deg or yaw_rad (not both) -> has_yaw, yaw in rad. False on an issue.
bool readYaw(MapReader& m, const std::string& prefix, Report& r, bool& has_yaw, double& yaw, std::string* key_used) {
  has_yaw = false;
  const bool deg = m.has("yaw_deg"), rad = m.has("yaw_rad");
  if (deg && rad) {
    r.add(prefix + ".yaw_deg", "give yaw_deg or yaw_rad, not both", m.line());
    m.accept("yaw_deg");
    m.accept("yaw_rad");
    return false;
  }
  const std::size_t before = r.issues.size();
  double v = 0.0;
  m.number(deg ? "yaw_deg" : "yaw_rad", v);
  if (r.issues.size() != before) return false;
  if (!deg && !rad) return true;
  const std::string key = deg ? "yaw_deg" : "yaw_rad";
  if (!std::isfinite(v)) {
    const auto it = r.lines.find(prefix + "." + key);
    r.add(prefix + "." + key, "must be a finite number, got " + num(v), it != r.lines.end() ? it->second : m.line());
    return false;
  }
  has_yaw = true;
  yaw = deg ? v * kDegToRad : v;
  if (key_used) *key_used = key;
  return true;
}

void readPoints(const YAML::Node& list, const std::string& prefix, Expander& x, Report& r) {
  if (!list.IsSequence() || list.size() == 0) {
    r.add(prefix, "expected a non-empty list of points {t_s, p_H, yaw_deg}", lineOf(list));
    return;
  }
  if (!x.room(list.size(), prefix, lineOf(list))) return;
  const double t0 = x.t();
  double t_last = 0.0;
  Eigen::Vector3d p_last = x.p();
  bool all_ok = true;
  for (std::size_t j = 0; j < list.size(); ++j) {
    const std::string f = prefix + "[" + std::to_string(j) + "]";
    const YAML::Node e = list[j];
    if (!e.IsMap()) {
      r.add(f, "expected a point {t_s: ..., p_H: [x, y, z]}", lineOf(e));
      all_ok = false;
      continue;
    }
    MapReader m(e, f, r);
    const std::size_t before = r.issues.size();
    double t = 0.0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    m.number("t_s", t, true);
    m.vec3("p_H", p, true);
    bool has_yaw = false;
    double yaw = 0.0;
    PointOrigin o{f, lineOf(e), "", true};
    std::string yaw_key = "yaw_deg";
    readYaw(m, f, r, has_yaw, yaw, &yaw_key);
    m.finish();
    if (r.issues.size() != before) {
      all_ok = false;
      continue;
    }
    if (!std::isfinite(t) || t < 0.0) {
      r.add(f + ".t_s", "must be a finite time from the piece's start (>= 0 s), got " + num(t), lineOf(e["t_s"]));
      all_ok = false;
      continue;
    }
    o.where = yaw_key;  // which heading key the point used, for the validator's yaw issues
    x.emitAlways(t0 + t, p, has_yaw, yaw, o);
    t_last = t;
    p_last = p;
  }
  if (all_ok) x.advanceTo(t0 + t_last, p_last);
}

// The CSV file of points: a header naming the columns (t_s, x_m, y_m, z_m and
// optionally yaw_deg or yaw_rad, in any order), then one point per line; '#'
// lines and blank lines are skipped. Times from the piece's start.
void readCsv(const std::string& value, const std::string& field, int line, const std::string& base_dir, Expander& x,
             Report& r) {
  if (value.empty()) {
    r.add(field, "expected the path of a CSV file of points", line);
    return;
  }
  const fs::path path = fs::path(value).is_absolute() ? fs::path(value) : fs::path(base_dir.empty() ? "." : base_dir) / value;
  Report file_report;
  const auto text = readSmallFile(path.string(), file_report);
  if (!text) {
    for (const auto& i : file_report.issues) r.add(field, i.message, line);
    return;
  }
  const std::string name = fs::path(value).filename().string();
  auto fail = [&](int csv_line, const std::string& msg) {
    r.add(field, name + (csv_line > 0 ? " line " + std::to_string(csv_line) : "") + ": " + msg, line);
  };
  std::istringstream in(*text);
  std::string row;
  int n = 0;
  std::map<std::string, std::size_t> col;
  std::size_t ncol = 0;
  const double t0 = x.t();
  double t_last = 0.0;
  Eigen::Vector3d p_last = x.p();
  std::size_t points = 0;
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::string cur;
    for (char c : s) {
      if (c == ',') {
        v.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    v.push_back(cur);
    for (auto& e : v) {
      const auto a = e.find_first_not_of(" \t"), b = e.find_last_not_of(" \t");
      e = a == std::string::npos ? std::string() : e.substr(a, b - a + 1);
    }
    return v;
  };
  while (std::getline(in, row)) {
    ++n;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    const auto first = row.find_first_not_of(" \t");
    if (first == std::string::npos || row[first] == '#') continue;
    const auto cells = split(row);
    if (col.empty()) {  // the header
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const std::string& c = cells[k];
        if (c != "t_s" && c != "x_m" && c != "y_m" && c != "z_m" && c != "yaw_deg" && c != "yaw_rad") {
          fail(n, "unknown column '" + c + "' (columns: t_s, x_m, y_m, z_m, and yaw_deg or yaw_rad)");
          return;
        }
        if (!col.emplace(c, k).second) {
          fail(n, "column '" + c + "' appears twice");
          return;
        }
      }
      for (const char* need : {"t_s", "x_m", "y_m", "z_m"})
        if (!col.count(need)) {
          fail(n, std::string("the header lacks column '") + need + "' (first line: t_s,x_m,y_m,z_m[,yaw_deg])");
          return;
        }
      if (col.count("yaw_deg") && col.count("yaw_rad")) {
        fail(n, "give yaw_deg or yaw_rad, not both");
        return;
      }
      ncol = cells.size();
      continue;
    }
    if (cells.size() != ncol) {
      fail(n, "expected " + std::to_string(ncol) + " values as in the header, got " + std::to_string(cells.size()));
      return;
    }
    double v[6] = {0, 0, 0, 0, 0, 0};
    const char* names[6] = {"t_s", "x_m", "y_m", "z_m", "yaw_deg", "yaw_rad"};
    for (int k = 0; k < 6; ++k) {
      const auto it = col.find(names[k]);
      if (it == col.end()) continue;
      const std::string& s = cells[it->second];
      char* end = nullptr;
      v[k] = s.empty() ? NAN : std::strtod(s.c_str(), &end);
      if (s.empty() || end == nullptr || *end != '\0' || !std::isfinite(v[k])) {
        fail(n, std::string("column ") + names[k] + ": expected a finite number, got '" + s + "'");
        return;
      }
    }
    if (v[0] < 0.0) {
      fail(n, "t_s must be a time from the piece's start (>= 0 s), got " + num(v[0]));
      return;
    }
    if (!x.room(1, field, line)) return;
    const bool has_yaw = col.count("yaw_deg") || col.count("yaw_rad");
    const double yaw = col.count("yaw_deg") ? v[4] * kDegToRad : v[5];
    p_last = Eigen::Vector3d(v[1], v[2], v[3]);
    t_last = v[0];
    x.emitAlways(t0 + t_last, p_last, has_yaw, yaw, PointOrigin{field, line, name + " line " + std::to_string(n), false});
    ++points;
  }
  if (col.empty()) {
    fail(-1, "is empty: expected a header line t_s,x_m,y_m,z_m[,yaw_deg] and points");
    return;
  }
  if (points == 0) {
    fail(-1, "has a header but no points");
    return;
  }
  x.advanceTo(t0 + t_last, p_last);
}

void readHover(MapReader& m, const std::string& f, Expander& x, Report& r) {
  double d = 0.0;
  bool has_yaw = false;
  double yaw = 0.0;
  const bool ok = positive(m, "duration_s", d, f, r, true) & readYaw(m, f, r, has_yaw, yaw, nullptr);
  m.finish();
  if (!ok || !x.room(2, f, m.line())) return;
  const PointOrigin o{f, m.line(), "", false};
  x.emit(x.t(), x.p(), has_yaw, yaw, o);
  x.emit(x.t() + d, x.p(), has_yaw, yaw, o);
  x.advanceTo(x.t() + d, x.p());
}

void readStep(MapReader& m, const std::string& f, Expander& x, Report& r) {
  const bool to = m.has("to_m"), by = m.has("by_m");
  if (to == by) r.add(f, "give the step's target as to_m (offset from the hover point) or by_m (from here), one of them", m.line());
  Eigen::Vector3d target = x.p(), v = Eigen::Vector3d::Zero();
  const std::size_t before = r.issues.size();
  if (to) m.vec3("to_m", v);
  if (by) m.vec3("by_m", v);
  double hold = 0.0;
  bool has_yaw = false;
  double yaw = 0.0;
  const bool ok = positive(m, "hold_s", hold, f, r, true) & readYaw(m, f, r, has_yaw, yaw, nullptr);
  m.finish();
  if (!ok || r.issues.size() != before || to == by || !x.room(3, f, m.line())) return;
  target = to ? v : Eigen::Vector3d(x.p() + v);
  const PointOrigin o{f, m.line(), "", false};
  x.emit(x.t(), x.p(), has_yaw, yaw, o);
  x.emit(x.t(), target, has_yaw, yaw, o);  // the same time: a step
  x.emit(x.t() + hold, target, has_yaw, yaw, o);
  x.advanceTo(x.t() + hold, target);
}

// Lemniscate of Gerono around the present point (the control tests' figure,
// docs/control.md): x = A_x sin(w t), y = A_y sin(2 w t), w = 2 pi / period;
// it starts and ends at the centre; peak speed w sqrt(A_x^2 + 4 A_y^2) there.
void readFigureEight(MapReader& m, const std::string& f, double max_speed, Expander& x, Report& r) {
  const std::size_t before = r.issues.size();
  double ax = 0.0, ay = 0.0, period = 0.0, sample = 0.25;
  long long cycles = 1;
  m.number("amplitude_x_m", ax, true);
  m.number("amplitude_y_m", ay, true);
  const bool period_ok = positive(m, "period_s", period, f, r, true);
  m.integer("cycles", cycles, 1, 1000);
  const bool sample_ok = positive(m, "sample_s", sample, f, r, false);
  bool has_yaw = false;
  double yaw = 0.0;
  const bool yaw_ok = readYaw(m, f, r, has_yaw, yaw, nullptr);
  m.finish();
  if (r.issues.size() != before || !period_ok || !sample_ok || !yaw_ok) return;
  auto lineOfKey = [&](const char* k) {
    const auto it = r.lines.find(f + "." + k);
    return it != r.lines.end() ? it->second : m.line();
  };
  bool ok = true;
  for (const auto& [key, a] : {std::pair<const char*, double>{"amplitude_x_m", ax}, {"amplitude_y_m", ay}}) {
    if (!std::isfinite(a) || a < 0.0 || a > mission::kMaxTrajectoryOffset_m) {
      r.add(f + "." + key, "must be in [0, " + num(mission::kMaxTrajectoryOffset_m) + "] m, got " + num(a), lineOfKey(key));
      ok = false;
    }
  }
  if (ok && ax == 0.0 && ay == 0.0) {
    r.add(f, "amplitude_x_m and amplitude_y_m must not both be zero", m.line());
    ok = false;
  }
  if (sample > period / 8.0) {
    r.add(f + ".sample_s", "must be at most period_s / 8 = " + num(period / 8.0) + " s, got " + num(sample),
          lineOfKey("sample_s"));
    ok = false;
  }
  if (!ok) return;
  const double w = 2.0 * kPi / period;
  const double peak = w * std::sqrt(ax * ax + 4.0 * ay * ay);
  if (std::isfinite(max_speed) && peak > max_speed) {
    r.add(f + ".period_s",
          "the figure-eight's peak speed (through the centre) is " + num(peak) + " m/s, above max_speed_m_s " +
              num(max_speed) + ": period_s must be at least " +
              num(2.0 * kPi * std::sqrt(ax * ax + 4.0 * ay * ay) / max_speed) + " s",
          lineOfKey("period_s"));
    return;
  }
  const double duration = period * static_cast<double>(cycles);
  const double nd = std::ceil(duration / sample - 1e-9);
  // Counted before anything is generated.
  if (!x.room(static_cast<std::size_t>(std::min(nd, 1e9)) + 1, f, m.line())) return;
  const auto n = static_cast<std::size_t>(nd);
  const double t0 = x.t();
  const Eigen::Vector3d c = x.p();
  PointOrigin o{f, m.line(), "expanded point 0", false};
  x.emit(t0, c, has_yaw, yaw, o);
  for (std::size_t k = 1; k <= n; ++k) {
    const double tau = duration * static_cast<double>(k) / static_cast<double>(n);
    // The last sample is the centre exactly (sin of whole turns is not 0 in doubles).
    const Eigen::Vector3d p = k == n ? c : Eigen::Vector3d(c + Eigen::Vector3d(ax * std::sin(w * tau), ay * std::sin(2.0 * w * tau), 0.0));
    o.where = "expanded point " + std::to_string(k);
    x.emit(t0 + tau, p, has_yaw, yaw, o);
  }
  x.advanceTo(t0 + duration, c);
}

}  // namespace

void readTrajectory(const YAML::Node& node, int line, const std::string& base_dir, double max_speed_m_s,
                    mission::MissionPlan& plan, std::vector<PointOrigin>& origins, Report& report) {
  plan.trajectory.clear();
  origins.clear();
  if (!node.IsSequence() || node.size() == 0) {
    report.add("trajectory",
               "expected a non-empty list of pieces (points, csv, hover, step, figure_eight), flown in order", line);
    return;
  }
  Expander x(plan, origins, report);
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string f = "trajectory[" + std::to_string(i) + "]";
    const YAML::Node piece = node[i];
    if (!piece.IsMap()) {
      report.add(f, "expected one of points:, csv:, hover:, step:, figure_eight:", lineOf(piece));
      return;
    }
    MapReader m(piece, f, report);
    std::vector<const char*> kinds;
    for (const char* k : kKinds)
      if (m.has(k)) kinds.push_back(k);
    if (kinds.size() != 1) {
      report.add(f, kinds.empty() ? "expected one of points:, csv:, hover:, step:, figure_eight:"
                                  : "a piece is one of points, csv, hover, step, figure_eight; list them as separate pieces",
                 m.line());
      for (const char* k : kinds) m.accept(k);
      m.finish();
      return;  // later pieces start where this one ends: stop here
    }
    const std::string kind = kinds.front();
    const std::size_t before = report.issues.size();
    if (kind == "points") {
      m.accept("points");
      m.finish();
      readPoints(piece["points"], f + ".points", x, report);
    } else if (kind == "csv") {
      std::string path;
      m.text("csv", path);
      m.finish();
      if (report.issues.size() == before) readCsv(path, f + ".csv", lineOf(piece["csv"]), base_dir, x, report);
    } else {
      auto c = m.child(kind.c_str());
      m.finish();
      if (c) {
        if (kind == "hover") readHover(*c, f + ".hover", x, report);
        else if (kind == "step") readStep(*c, f + ".step", x, report);
        else readFigureEight(*c, f + ".figure_eight", max_speed_m_s, x, report);
      }
    }
    if (report.issues.size() != before) return;  // the next piece would start from a wrong point
  }
}

std::vector<Issue> mapTrajectoryIssues(const std::vector<Issue>& issues, const std::vector<PointOrigin>& origins,
                                       int trajectory_line) {
  std::vector<Issue> out;
  std::map<std::string, std::size_t> first;  // field -> index in out
  std::map<std::string, int> more;
  for (const auto& is : issues) {
    std::size_t k = 0;
    int used = 0;
    if (std::sscanf(is.field.c_str(), "trajectory[%zu]%n", &k, &used) != 1 || used <= 0 || k >= origins.size()) {
      Issue i = is;
      if (is.field.rfind("trajectory", 0) == 0) i.line = trajectory_line;
      out.push_back(i);
      continue;
    }
    const PointOrigin& o = origins[k];
    std::string suffix = is.field.substr(static_cast<std::size_t>(used));  // "", ".t_s", ".p_H", ".yaw_rad"
    Issue i;
    i.line = o.line;
    if (o.single) {
      if (suffix == ".yaw_rad") suffix = "." + o.where;  // the key the point used (yaw_deg or yaw_rad)
      i.field = o.field + suffix;
      i.message = is.message;
    } else {
      i.field = o.field;
      std::string at = o.where;
      if (!suffix.empty()) at += (at.empty() ? "" : " ") + suffix.substr(1);
      i.message = at.empty() ? is.message : at + ": " + is.message;
    }
    const auto it = first.find(i.field);
    if (it != first.end()) {
      ++more[i.field];
      continue;
    }
    first[i.field] = out.size();
    out.push_back(i);
  }
  for (const auto& [f, n] : more) out[first[f]].message += " (and " + std::to_string(n) + " more such points)";
  return out;
}

}  // namespace mcq::ground::detail
