#include "report/status_line.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace mcq::ground {

namespace {

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::string fit(std::string s, int width) {
  const auto w = static_cast<std::size_t>(std::max(width, 1));
  s.resize(w, ' ');
  return s;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string renderStatusLine(const StatusView& v, int width) {
  if (v.link_lost) {
    std::string s = "LINK LOST (no telemetry for " + fmt("%.1f", v.since_last_telemetry_s) + " s)";
    if (!v.phase.empty()) s += "  last phase " + upper(v.phase);
    return fit(s, width);
  }
  std::string phase = upper(v.phase.empty() ? "unknown" : v.phase);
  if (phase.size() < 10) phase.resize(10, ' ');
  phase += ' ';
  std::string time = fmt("%4.0f", v.mission_time_s);
  if (v.time_budget_s > 0.0) time += fmt("/%.0f", v.time_budget_s);
  time += " s";
  const std::string bat =
      std::isfinite(v.battery_soc) ? "bat " + fmt("%3.0f", 100.0 * v.battery_soc) + "%" : "bat --%";
  const std::string vol = "vol " + fmt("%.0f", v.explored_volume_m3) + " m3";
  const std::string base = "base " + fmt("%.1f", v.distance_from_base_m) + " m";
  std::string goal = "goal none";
  if (v.goal_valid) {
    goal = "goal " + (v.goal_kind.empty() ? std::string() : v.goal_kind + " ") + "(" +
           fmt("%.1f", v.goal_W.x()) + ", " + fmt("%.1f", v.goal_W.y()) + ", " +
           fmt("%.1f", v.goal_W.z()) + ")";
  }
  const std::string tail = "  " + bat + "  " + vol + "  " + base + "  " + goal;
  const int fixed = static_cast<int>(phase.size() + time.size() + tail.size());
  // " [" + cells + "]"
  const int room = width - fixed - 3;
  std::string bar;
  if (v.time_budget_s > 0.0 && room >= 5) {
    const int cells = std::min(room, 30);
    const double frac = std::clamp(v.mission_time_s / v.time_budget_s, 0.0, 1.0);
    const int filled = static_cast<int>(std::lround(frac * cells));
    bar = " [" + std::string(static_cast<std::size_t>(filled), '#') +
          std::string(static_cast<std::size_t>(cells - filled), '.') + "]";
  }
  return fit(phase + time + bar + tail, width);
}

}  // namespace mcq::ground
