#include "report/expectations.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <set>
#include <sstream>

#include "report/csv_reader.hpp"
#include "report/run_files.hpp"

namespace mcq::ground {
namespace {

std::string num(double v, int decimals = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double toDouble(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : std::nan("");
  } catch (const std::exception&) {
    return std::nan("");
  }
}

struct RunView {
  bool telemetry_ok = false, events_ok = false;
  std::string telemetry_error, events_error;
  std::vector<std::string> phases_seen;
  std::string last_phase;
  double explored = std::nan(""), mission_time = std::nan(""), soc = std::nan(""), distance = std::nan("");
  double repositions = std::nan("");
  std::multiset<std::string> event_codes;
  std::vector<std::string> event_texts;
  long long collisions = 0;
};

// The last row with a finite value in a column.
double lastFinite(const CsvTable& t, const std::string& col) {
  const auto c = t.column(col);
  if (!c) return std::nan("");
  for (auto it = t.rows.rbegin(); it != t.rows.rend(); ++it) {
    const double v = toDouble((*it)[*c]);
    if (std::isfinite(v)) return v;
  }
  return std::nan("");
}

RunView view(const std::string& run_dir) {
  RunView v;
  namespace fs = std::filesystem;
  try {
    const auto t = readCsvFile((fs::path(run_dir) / kTelemetryCsv).string());
    const auto phase = t.column("phase");
    if (!phase) throw std::runtime_error("telemetry.csv has no 'phase' column");
    if (t.rows.empty()) throw std::runtime_error("telemetry.csv has no rows");
    std::set<std::string> seen;
    for (const auto& r : t.rows)
      if (seen.insert(r[*phase]).second) v.phases_seen.push_back(r[*phase]);
    v.last_phase = t.rows.back()[*phase];
    v.explored = lastFinite(t, "explored_volume_m3");
    v.mission_time = lastFinite(t, "mission_time_s");
    v.soc = lastFinite(t, "battery_soc");
    v.distance = lastFinite(t, "distance_from_base_m");
    v.repositions = lastFinite(t, "repositions");
    v.telemetry_ok = true;
  } catch (const std::exception& e) {
    v.telemetry_error = e.what();
  }
  try {
    const auto t = readCsvFile((fs::path(run_dir) / kEventsCsv).string());
    const auto code = t.column("code"), source = t.column("source");
    if (!code || !source) throw std::runtime_error("events.csv has no 'code'/'source' column");
    for (const auto& r : t.rows) {
      v.event_codes.insert(r[*code]);
      if (const auto text = t.column("text")) v.event_texts.push_back(r[*text]);
      if (r[*code] == "collision" && r[*source] == "sim") ++v.collisions;
    }
    v.events_ok = true;
  } catch (const std::exception& e) {
    v.events_error = e.what();
  }
  return v;
}

}  // namespace

std::vector<ExpectationCheck> checkExpectations(const ScenarioExpectations& x, const std::string& run_dir) {
  const RunView v = view(run_dir);
  std::vector<ExpectationCheck> out;
  auto needTelemetry = [&](const std::string& name) {
    if (v.telemetry_ok) return true;
    out.push_back({name, false, "no telemetry: " + v.telemetry_error});
    return false;
  };
  auto needEvents = [&](const std::string& name) {
    if (v.events_ok) return true;
    out.push_back({name, false, "no events: " + v.events_error});
    return false;
  };
  // A bound on a measured value; a value that was never recorded fails.
  auto bound = [&](const std::string& name, double value, double limit, bool at_least, const std::string& what,
                   const std::string& unit) {
    if (!needTelemetry(name)) return;
    if (!std::isfinite(value)) {
      out.push_back({name, false, what + " was not recorded"});
      return;
    }
    const bool ok = at_least ? value >= limit : value <= limit;
    out.push_back({name, ok, what + " " + num(value, 3) + unit + (at_least ? " >= " : " <= ") + num(limit, 3) + unit});
  };

  if (x.outcome && needTelemetry("outcome"))
    out.push_back({"outcome", v.last_phase == *x.outcome,
                   "last phase '" + v.last_phase + "', expected '" + *x.outcome + "'"});
  if (x.min_explored_m3) bound("min_explored_m3", v.explored, *x.min_explored_m3, true, "explored", " m^3");
  if (x.max_collisions && needEvents("max_collisions"))
    out.push_back({"max_collisions", v.collisions <= *x.max_collisions,
                   std::to_string(v.collisions) + " collision events <= " + std::to_string(*x.max_collisions)});
  if (x.min_repositions)
    bound("min_repositions", v.repositions, static_cast<double>(*x.min_repositions), true, "re-positions", "");
  if (x.max_repositions)
    bound("max_repositions", v.repositions, static_cast<double>(*x.max_repositions), false, "re-positions", "");
  if (x.max_mission_time_s) bound("max_mission_time_s", v.mission_time, *x.max_mission_time_s, false, "mission time", " s");
  if (x.min_final_soc) bound("min_final_soc", v.soc, *x.min_final_soc, true, "final state of charge", "");
  if (x.max_final_distance_from_base_m)
    bound("max_final_distance_from_base_m", v.distance, *x.max_final_distance_from_base_m, false,
          "final distance from base", " m");
  for (const auto& p : x.phases) {
    if (!needTelemetry("phases")) break;
    bool seen = false;
    for (const auto& s : v.phases_seen) seen |= s == p;
    std::string all;
    for (const auto& s : v.phases_seen) all += (all.empty() ? "" : " ") + s;
    out.push_back({"phases", seen, "phase '" + p + "' " + (seen ? "seen" : "never seen") + " (phases: " + all + ")"});
  }
  for (const auto& e : x.events) {
    if (!needEvents("events")) break;
    const auto n = v.event_codes.count(e);
    out.push_back({"events", n > 0, "event '" + e + "' recorded " + std::to_string(n) + " times (>= 1)"});
  }
  for (const auto& e : x.absent_events) {
    if (!needEvents("absent_events")) break;
    const auto n = v.event_codes.count(e);
    out.push_back({"absent_events", n == 0, "event '" + e + "' recorded " + std::to_string(n) + " times (expected none)"});
  }
  for (const auto& frag : x.event_texts) {
    if (!needEvents("event_texts")) break;
    std::size_t n = 0;
    for (const auto& t : v.event_texts) n += t.find(frag) != std::string::npos ? 1 : 0;
    out.push_back({"event_texts", n > 0, "'" + frag + "' in " + std::to_string(n) + " event texts (>= 1)"});
  }
  return out;
}

bool allPass(const std::vector<ExpectationCheck>& checks) {
  for (const auto& c : checks)
    if (!c.pass) return false;
  return !checks.empty();
}

std::string verdictText(const std::vector<ExpectationCheck>& checks) {
  std::ostringstream o;
  o << (allPass(checks) ? "PASS" : "FAIL") << "\n";
  for (const auto& c : checks) o << (c.pass ? "PASS " : "FAIL ") << c.name << ": " << c.detail << "\n";
  return o.str();
}

}  // namespace mcq::ground
