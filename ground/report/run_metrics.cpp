#include "report/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "report/run_files.hpp"

namespace mcq::ground {

namespace fs = std::filesystem;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

double toNumber(const std::string& s) {
  if (s.empty()) return kNan;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : kNan;
  } catch (const std::exception&) {
    return kNan;  // "nan", text: not a number, left out of every figure
  }
}

std::vector<double> numbers(const CsvTable& t, std::size_t col, const std::vector<std::size_t>& rows) {
  std::vector<double> v;
  v.reserve(rows.size());
  for (auto r : rows) v.push_back(toNumber(t.rows[r][col]));
  return v;
}

bool isExploring(const std::string& phase) { return phase == "explore" || phase == "reposition"; }

// Velocity of the samples: the columns if recorded, else central differences of position.
void velocities(const CsvTable& t, const std::vector<std::size_t>& rows, const RunSeries& r,
                std::vector<double>& vx, std::vector<double>& vy, std::vector<double>& vz, bool& derived) {
  const auto cx = t.column("vx_m_s"), cy = t.column("vy_m_s"), cz = t.column("vz_m_s");
  derived = !(cx && cy && cz);
  if (!derived) {
    vx = numbers(t, *cx, rows);
    vy = numbers(t, *cy, rows);
    vz = numbers(t, *cz, rows);
    return;
  }
  const std::size_t n = r.t_s.size();
  vx.assign(n, kNan);
  vy.assign(n, kNan);
  vz.assign(n, kNan);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : i;
    const double dt = r.t_s[b] - r.t_s[a];
    if (!(dt > 0.0)) continue;
    vx[i] = (r.x_m[b] - r.x_m[a]) / dt;
    vy[i] = (r.y_m[b] - r.y_m[a]) / dt;
    vz[i] = (r.z_m[b] - r.z_m[a]) / dt;
  }
}

}  // namespace

RunSeries seriesFromTable(const CsvTable& t, const std::string& label, const std::string& source) {
  RunSeries r;
  r.label = label;
  r.source = source;
  for (const char* need : {"t_s", "x_m", "y_m", "z_m"})
    if (!t.column(need))
      throw std::runtime_error(source + ": missing column '" + need +
                               "' (a run needs t_s, x_m, y_m, z_m; see docs/comparison.md)");
  const auto ct = *t.column("t_s");
  const std::size_t cpos[3] = {*t.column("x_m"), *t.column("y_m"), *t.column("z_m")};
  const auto cphase = t.column("phase");
  // The run starts with the mission: samples before it (idle on the pad,
  // waiting for the start command) are not part of what is compared.
  std::vector<std::size_t> rows;
  bool started = !cphase.has_value();
  double t0 = kNan, t_prev = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& row = t.rows[i];
    if (cphase && !started) started = row[*cphase] != "idle" && !row[*cphase].empty();
    if (!started) continue;
    const double ts = toNumber(row[ct]);
    // A row cut short (a crash while writing) or out of order is left out.
    if (!std::isfinite(ts) || ts < t_prev) continue;
    if (!std::isfinite(toNumber(row[cpos[0]])) || !std::isfinite(toNumber(row[cpos[1]])) ||
        !std::isfinite(toNumber(row[cpos[2]])))
      continue;
    if (std::isnan(t0)) t0 = ts;
    t_prev = ts;
    rows.push_back(i);
  }
  if (rows.size() < 2)
    throw std::runtime_error(source + ": fewer than two samples of a mission (" + std::to_string(rows.size()) +
                             " after the start)");
  for (auto i : rows) r.t_s.push_back(toNumber(t.rows[i][ct]) - t0);
  for (auto i : rows) r.exploring.push_back(!cphase || isExploring(t.rows[i][*cphase]));
  if (!cphase) r.notes.push_back("no phase column: every sample counts as exploring");
  r.x_m = numbers(t, *t.column("x_m"), rows);
  r.y_m = numbers(t, *t.column("y_m"), rows);
  r.z_m = numbers(t, *t.column("z_m"), rows);

  std::vector<double> vx, vy, vz;
  bool v_derived = false;
  velocities(t, rows, r, vx, vy, vz, v_derived);
  if (v_derived) r.notes.push_back("no vx/vy/vz columns: velocity from position differences");

  if (auto c = t.column("forward_speed_m_s")) {
    r.forward_m_s = numbers(t, *c, rows);
  } else if (auto cy = t.column("yaw_rad")) {
    // Forward velocity: the horizontal velocity along the heading (negative flying backwards).
    const auto yaw = numbers(t, *cy, rows);
    for (std::size_t i = 0; i < rows.size(); ++i)
      r.forward_m_s.push_back(vx[i] * std::cos(yaw[i]) + vy[i] * std::sin(yaw[i]));
    r.notes.push_back("no forward_speed_m_s column: velocity projected on yaw_rad");
  } else {
    for (std::size_t i = 0; i < rows.size(); ++i) r.forward_m_s.push_back(std::hypot(vx[i], vy[i]));
    r.notes.push_back("no forward_speed_m_s or yaw_rad column: horizontal speed used (never negative)");
  }

  if (auto c = t.column("accel_m_s2")) {
    r.accel_m_s2 = numbers(t, *c, rows);
  } else {
    r.accel_m_s2.assign(rows.size(), kNan);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double dt = r.t_s[i] - r.t_s[i - 1];
      if (dt > 0.0)
        r.accel_m_s2[i] = std::sqrt(std::pow(vx[i] - vx[i - 1], 2) + std::pow(vy[i] - vy[i - 1], 2) +
                                    std::pow(vz[i] - vz[i - 1], 2)) / dt;
    }
    r.notes.push_back("no accel_m_s2 column: |dv/dt| between samples");
  }

  // The paper's acceleration samples: signed change of forward velocity per second.
  r.fwd_accel_m_s2.assign(rows.size(), kNan);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double dt = r.t_s[i] - r.t_s[i - 1];
    if (dt > 0.0) r.fwd_accel_m_s2[i] = (r.forward_m_s[i] - r.forward_m_s[i - 1]) / dt;
  }
  if (auto c = t.column("yaw_rate_rad_s")) {
    r.yaw_rate_rad_s = numbers(t, *c, rows);
  } else if (auto cy = t.column("yaw_rad")) {
    const auto yaw = numbers(t, *cy, rows);
    r.yaw_rate_rad_s.assign(rows.size(), kNan);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double dt = r.t_s[i] - r.t_s[i - 1];
      const double d = std::remainder(yaw[i] - yaw[i - 1], 2.0 * M_PI);  // shortest turn
      if (dt > 0.0) r.yaw_rate_rad_s[i] = d / dt;
    }
  }

  if (auto c = t.column("explored_volume_m3")) r.explored_m3 = numbers(t, *c, rows);
  else r.notes.push_back("no explored_volume_m3 column: volume figures n/a");
  if (auto c = t.column("distance_from_base_m")) {
    r.distance_m = numbers(t, *c, rows);
  } else {
    for (std::size_t i = 0; i < rows.size(); ++i)
      r.distance_m.push_back(std::sqrt(std::pow(r.x_m[i] - r.x_m[0], 2) + std::pow(r.y_m[i] - r.y_m[0], 2) +
                                       std::pow(r.z_m[i] - r.z_m[0], 2)));
    r.notes.push_back("no distance_from_base_m column: distance from the first sample");
  }
  if (auto c = t.column("energy_used_J")) r.energy_J = numbers(t, *c, rows);
  if (auto c = t.column("repositions")) r.repositions = numbers(t, *c, rows);
  return r;
}

std::string runRecordFile(const std::string& run_dir) {
  // The onboard record (10 Hz, written as it flies) is the finer one; the
  // ground's telemetry (what the link delivered) is the fallback.
  std::error_code ec;
  for (const fs::path& f : {fs::path(run_dir) / "flight" / "flight_log.csv", fs::path(run_dir) / kTelemetryCsv})
    if (fs::is_regular_file(f, ec)) return f.string();
  return "";
}

RunSeries loadRun(const std::string& path, const std::string& label) {
  std::error_code ec;
  fs::path file(path);
  if (fs::is_directory(file, ec)) {
    file = runRecordFile(path);
    if (file.empty())
      throw std::runtime_error("run directory '" + path + "' holds neither flight/flight_log.csv nor " +
                               kTelemetryCsv);
  } else if (!fs::is_regular_file(file, ec)) {
    throw std::runtime_error("run '" + path + "' does not exist (give a run directory or a CSV file)");
  }
  return seriesFromTable(readCsvFile(file.string()), label, file.string());
}

SampleStats sampleStats(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  SampleStats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  // Nearest-rank quantiles: values that occurred, no interpolation.
  auto q = [&](double p) {
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
  };
  s.median = q(0.5);
  s.p05 = q(0.05);
  s.p95 = q(0.95);
  s.max = v.back();
  return s;
}

std::optional<double> valueAt(const std::vector<double>& t, const std::vector<double>& v, double tq) {
  if (t.empty() || v.size() != t.size() || tq < t.front() || tq > t.back()) return std::nullopt;
  const auto it = std::lower_bound(t.begin(), t.end(), tq);
  const auto j = static_cast<std::size_t>(it - t.begin());
  if (t[j] == tq || j == 0) return std::isfinite(v[j]) ? std::optional<double>(v[j]) : std::nullopt;
  const double a = v[j - 1], b = v[j], w = (tq - t[j - 1]) / (t[j] - t[j - 1]);
  if (!std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
  return a + w * (b - a);
}

namespace {
std::optional<double> lastFinite(const std::vector<double>& v) {
  for (auto it = v.rbegin(); it != v.rend(); ++it)
    if (std::isfinite(*it)) return *it;
  return std::nullopt;
}
}  // namespace

RunMetrics computeRunMetrics(const RunSeries& r) {
  RunMetrics m;
  m.label = r.label;
  m.source = r.source;
  m.samples = r.t_s.size();
  m.duration_s = r.t_s.back() - r.t_s.front();
  std::vector<double> fwd, acc, facc;
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    if (i > 0) {
      // A sample's phase holds until the next one (the recorder samples it).
      if (r.exploring[i - 1]) m.exploring_s += r.t_s[i] - r.t_s[i - 1];
      const double d = std::sqrt(std::pow(r.x_m[i] - r.x_m[i - 1], 2) + std::pow(r.y_m[i] - r.y_m[i - 1], 2) +
                                 std::pow(r.z_m[i] - r.z_m[i - 1], 2));
      if (std::isfinite(d)) m.path_length_m += d;
    }
    if (std::isfinite(r.distance_m[i])) m.max_distance_m = std::max(m.max_distance_m, r.distance_m[i]);
    if (r.exploring[i]) {
      fwd.push_back(r.forward_m_s[i]);
      acc.push_back(r.accel_m_s2[i]);
      // A change across a phase boundary (into exploring) is not an exploring sample.
      if (i > 0 && r.exploring[i - 1] && i < r.fwd_accel_m_s2.size()) facc.push_back(r.fwd_accel_m_s2[i]);
    }
  }
  m.fwd_accel = sampleStats(facc);
  {
    std::size_t near = 0, n = 0;
    for (double a : facc)
      if (std::isfinite(a)) {
        ++n;
        near += std::abs(a) < 0.1 ? 1 : 0;
      }
    m.fwd_accel_near_zero_frac = n ? static_cast<double>(near) / static_cast<double>(n) : 0.0;
  }
  if (r.yaw_rate_rad_s.size() == r.t_s.size()) {
    // Over each interval the rate at its end (the sample describes it); the
    // energy of the interval is the difference of the energy-used column.
    double yaw = 0.0, e_all = 0.0, e_yaw = 0.0, t_all = 0.0, t_yaw = 0.0;
    bool any = false;
    const bool energy = r.energy_J.size() == r.t_s.size();
    for (std::size_t i = 1; i < r.t_s.size(); ++i) {
      const double dt = r.t_s[i] - r.t_s[i - 1], w = r.yaw_rate_rad_s[i];
      if (!(dt > 0.0) || !std::isfinite(w)) continue;
      any = true;
      yaw += std::abs(w) * dt;
      const bool yawing = std::abs(w) > 0.1;
      t_all += dt;
      if (yawing) t_yaw += dt;
      if (energy) {
        const double de = r.energy_J[i] - r.energy_J[i - 1];
        if (std::isfinite(de) && de >= 0.0) {
          e_all += de;
          if (yawing) e_yaw += de;
        }
      }
    }
    if (any) {
      m.yaw_total_rad = yaw;
      if (t_all > 0.0) m.yaw_time_frac = t_yaw / t_all;
      if (energy && e_all > 0.0) m.yaw_energy_frac = e_yaw / e_all;
    }
  }
  m.forward = sampleStats(fwd);
  m.accel = sampleStats(acc);
  std::size_t near = 0, n_fwd = 0, low = 0, n_acc = 0;
  for (double v : fwd)
    if (std::isfinite(v)) {
      ++n_fwd;
      near += std::abs(v) < 0.1 ? 1 : 0;
    }
  for (double a : acc)
    if (std::isfinite(a)) {
      ++n_acc;
      low += std::abs(a) < 0.1 ? 1 : 0;
    }
  m.near_hover_frac = n_fwd ? static_cast<double>(near) / static_cast<double>(n_fwd) : 0.0;
  m.low_accel_frac = n_acc ? static_cast<double>(low) / static_cast<double>(n_acc) : 0.0;
  if (!r.explored_m3.empty()) {
    m.explored_final_m3 = lastFinite(r.explored_m3);
    m.explored_at_600s_m3 = valueAt(r.t_s, r.explored_m3, 600.0);
    m.explored_at_900s_m3 = valueAt(r.t_s, r.explored_m3, 900.0);
    if (m.explored_final_m3 && m.exploring_s > 0.0) m.explored_per_exploring_s = *m.explored_final_m3 / m.exploring_s;
  }
  if (!r.energy_J.empty()) {
    m.energy_used_J = lastFinite(r.energy_J);
    if (m.energy_used_J && m.explored_final_m3 && *m.explored_final_m3 > 0.0)
      m.energy_per_m3_J = *m.energy_used_J / *m.explored_final_m3;
  }
  if (!r.repositions.empty()) m.repositions = lastFinite(r.repositions);
  return m;
}

}  // namespace mcq::ground
