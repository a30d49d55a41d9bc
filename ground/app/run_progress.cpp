#include "app/run_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "report/run_files.hpp"

namespace mcq::ground::app {
namespace {

// Rows are a few hundred bytes: the tail holds several whole ones.
constexpr std::streamoff kTailBytes = 8192;

std::size_t columnOf(const char* name) {
  const auto& c = telemetryColumns();
  return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  for (char ch : line) {
    if (ch == ',') out.emplace_back();
    else if (ch != '\r') out.back() += ch;
  }
  return out;
}

bool number(const std::string& text, double& v) {
  char* end = nullptr;
  v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && std::isfinite(v);
}

}  // namespace

std::optional<ProgressSample> lastTelemetryRow(const std::string& telemetry_csv) {
  std::ifstream in(telemetry_csv, std::ios::binary);
  if (!in) return std::nullopt;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size <= 0) return std::nullopt;
  const std::streamoff from = std::max<std::streamoff>(0, size - kTailBytes);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  tail.resize(static_cast<std::size_t>(in.gcount()));
  // The last line that has its newline: the recorder may be writing the next.
  const auto end = tail.rfind('\n');
  if (end == std::string::npos) return std::nullopt;
  const auto begin = tail.rfind('\n', end == 0 ? 0 : end - 1);
  const std::size_t b = begin == std::string::npos || end == 0 ? 0 : begin + 1;
  if (b == 0 && from > 0) return std::nullopt;  // a row longer than the tail: not ours
  const auto f = splitCsv(tail.substr(b, end - b));
  static const std::size_t t = columnOf("t_s"), phase = columnOf("phase"), mt = columnOf("mission_time_s"),
                           vol = columnOf("explored_volume_m3"), soc = columnOf("battery_soc");
  if (f.size() != telemetryColumns().size()) return std::nullopt;  // the header alone, or a foreign file
  ProgressSample s;
  if (!number(f[t], s.t_s)) return std::nullopt;  // the header line
  s.phase = f[phase];
  number(f[mt], s.mission_time_s);
  number(f[vol], s.explored_volume_m3);
  number(f[soc], s.battery_soc);
  return s;
}

std::string renderProgress(const ProgressSample& s, double time_budget_s, double wall_s, double speed_up) {
  char buf[256];
  int n = time_budget_s > 0
              ? std::snprintf(buf, sizeof buf, "mission %.0f/%.0f s", s.mission_time_s, time_budget_s)
              : std::snprintf(buf, sizeof buf, "mission %.0f s", s.mission_time_s);
  std::string out(buf, static_cast<std::size_t>(std::max(0, n)));
  n = std::snprintf(buf, sizeof buf, "  %s  %.0f m3  battery %.0f %%  wall %.0f s", s.phase.c_str(),
                    s.explored_volume_m3, 100.0 * s.battery_soc, wall_s);
  out.append(buf, static_cast<std::size_t>(std::max(0, n)));
  if (speed_up > 0) {
    n = std::snprintf(buf, sizeof buf, "  %.1fx real time", speed_up);
    out.append(buf, static_cast<std::size_t>(std::max(0, n)));
  }
  return out;
}

ProgressReporter::ProgressReporter(std::FILE* out, ProgressMode mode, std::string telemetry_csv,
                                   double time_budget_s, double every_s)
    : out_(out), mode_(mode), csv_(std::move(telemetry_csv)), budget_s_(time_budget_s), every_s_(every_s) {}

void ProgressReporter::poll(double wall_s) {
  if (mode_ == ProgressMode::kQuiet || wall_s < next_wall_s_) return;
  next_wall_s_ = wall_s + every_s_;
  const auto s = lastTelemetryRow(csv_);
  if (!s) return;
  if (!first_) {
    first_ = s;
    first_wall_s_ = wall_s;
  }
  // Lines: only news is printed (a mission paused in real time prints nothing).
  if (mode_ == ProgressMode::kLines && last_ && last_->t_s == s->t_s && last_->phase == s->phase) return;
  last_ = s;
  const double dwall = wall_s - first_wall_s_;
  const double speed_up = dwall > 1.0 ? (s->t_s - first_->t_s) / dwall : 0.0;
  const std::string line = renderProgress(*s, budget_s_, wall_s, speed_up);
  if (mode_ == ProgressMode::kInPlace) {
    std::fprintf(out_, "\r%-100s", line.c_str());
    open_line_ = true;
  } else {
    std::fprintf(out_, "[progress] %s\n", line.c_str());
  }
  std::fflush(out_);
  ++lines_;
}

void ProgressReporter::finish() {
  if (open_line_) std::fputc('\n', out_);
  open_line_ = false;
  std::fflush(out_);
}

ProgressMode progressModeFor(std::FILE* out, bool quiet) {
  if (quiet) return ProgressMode::kQuiet;
  return ::isatty(::fileno(out)) ? ProgressMode::kInPlace : ProgressMode::kLines;
}

}  // namespace mcq::ground::app
