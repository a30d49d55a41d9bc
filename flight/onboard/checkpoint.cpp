#include "onboard/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "mission/command.hpp"

namespace fs = std::filesystem;

namespace mcq::onboard {

namespace {

constexpr const char* kMagic = "mcq_flight_checkpoint";

// ---- writing: one "key value..." line per field ---------------------------
class Out {
 public:
  void num(const std::string& key, double v) { line(key, number(v)); }
  void u64(const std::string& key, std::uint64_t v) { line(key, std::to_string(v)); }
  void i64(const std::string& key, long long v) { line(key, std::to_string(v)); }
  void flag(const std::string& key, bool v) { line(key, v ? "1" : "0"); }
  void str(const std::string& key, const std::string& v) { line(key, quote(v)); }
  void vec3(const std::string& key, const Eigen::Vector3d& v) {
    line(key, number(v.x()) + " " + number(v.y()) + " " + number(v.z()));
  }
  void phase(const std::string& key, mission::Phase p) { line(key, mission::toString(p)); }
  void goal(const std::string& key, autonomy::GoalKind k) { line(key, autonomy::toString(k)); }
  void raw(const std::string& key, const std::string& value) { line(key, value); }
  static std::string number(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
  }
  static std::string quote(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') q += '\\', q += c;
      else if (c == '\n') q += "\\n";
      else q += c;
    }
    return q + "\"";
  }
  std::string text;

 private:
  void line(const std::string& key, const std::string& value) { text += key + " " + value + "\n"; }
};

// ---- reading ----------------------------------------------------------------
class In {
 public:
  In(const std::string& body, std::string source) : source_(std::move(source)) {
    std::istringstream s(body);
    std::string l;
    int n = 0;
    while (std::getline(s, l)) {
      ++n;
      if (l.empty()) continue;
      const auto sp = l.find(' ');
      const std::string key = l.substr(0, sp);
      const std::string rest = sp == std::string::npos ? "" : l.substr(sp + 1);
      if (!fields_.emplace(key, Field{rest, n}).second) fail(n, "key '" + key + "' appears twice");
    }
  }
  bool has(const std::string& key) const { return fields_.count(key) > 0; }
  double num(const std::string& key) const { return toNumber(key, one(key)); }
  std::uint64_t u64(const std::string& key) const {
    const std::string v = one(key);
    char* end = nullptr;
    errno = 0;
    const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno != 0 || v[0] == '-') bad(key, "not a whole number: '" + v + "'");
    return x;
  }
  std::uint32_t u32(const std::string& key) const {
    const auto x = u64(key);
    if (x > 0xffffffffull) bad(key, "out of range");
    return static_cast<std::uint32_t>(x);
  }
  long long i64(const std::string& key) const {
    const std::string v = one(key);
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno != 0) bad(key, "not a whole number: '" + v + "'");
    return x;
  }
  bool flag(const std::string& key) const {
    const std::string v = one(key);
    if (v != "0" && v != "1") bad(key, "not 0 or 1: '" + v + "'");
    return v == "1";
  }
  std::string str(const std::string& key) const {
    const auto& f = field(key);
    std::size_t at = 0;
    std::string s;
    if (!unquote(f.rest, at, s) || at != f.rest.size()) bad(key, "not a quoted text");
    return s;
  }
  Eigen::Vector3d vec3(const std::string& key) const {
    const auto t = tokens(key);
    if (t.size() != 3) bad(key, "expected 3 numbers");
    return {toNumber(key, t[0]), toNumber(key, t[1]), toNumber(key, t[2])};
  }
  // A list of numbers; "-" is the empty list.
  std::vector<double> nums(const std::string& key) const {
    std::vector<double> v;
    const auto t = tokens(key);
    if (t.size() == 1 && t[0] == "-") return v;
    for (const auto& w : t) v.push_back(toNumber(key, w));
    return v;
  }
  std::uint64_t hex(const std::string& key) const {
    const std::string v = one(key);
    char* end = nullptr;
    errno = 0;
    const unsigned long long x = std::strtoull(v.c_str(), &end, 16);
    if (v.size() != 16 || *end != '\0' || errno != 0) bad(key, "not 16 hex digits: '" + v + "'");
    return x;
  }
  mission::Phase phase(const std::string& key) const {
    const std::string v = one(key);
    const auto p = mission::parsePhase(v);
    if (!p) bad(key, "unknown phase '" + v + "'");
    return *p;
  }
  autonomy::GoalKind goal(const std::string& key) const {
    const std::string v = one(key);
    for (auto k : {autonomy::GoalKind::None, autonomy::GoalKind::Direct, autonomy::GoalKind::Reposition,
                   autonomy::GoalKind::Home})
      if (v == autonomy::toString(k)) return k;
    bad(key, "unknown goal kind '" + v + "'");
  }
  // A "text number" pair (the maps: issuer and sequence, sample kind and count).
  std::pair<std::string, std::uint64_t> named(const std::string& key) const {
    const auto& f = field(key);
    std::size_t at = 0;
    std::string name;
    if (!unquote(f.rest, at, name) || at >= f.rest.size() || f.rest[at] != ' ') bad(key, "expected \"text\" number");
    const std::string n = f.rest.substr(at + 1);
    char* end = nullptr;
    const unsigned long long x = std::strtoull(n.c_str(), &end, 10);
    if (n.empty() || *end != '\0' || n[0] == '-') bad(key, "not a whole number: '" + n + "'");
    return {name, x};
  }
  [[noreturn]] void bad(const std::string& key, const std::string& why) const {
    const auto it = fields_.find(key);
    fail(it == fields_.end() ? 0 : it->second.line, "key '" + key + "': " + why);
  }
  [[noreturn]] void fail(int line, const std::string& why) const {
    throw CheckpointError("checkpoint " + source_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + why);
  }

 private:
  struct Field {
    std::string rest;
    int line = 0;
  };
  const Field& field(const std::string& key) const {
    const auto it = fields_.find(key);
    if (it == fields_.end()) fail(0, "key '" + key + "' missing");
    return it->second;
  }
  std::string one(const std::string& key) const {
    const auto& f = field(key);
    if (f.rest.empty() || f.rest.find(' ') != std::string::npos) bad(key, "expected one value");
    return f.rest;
  }
  std::vector<std::string> tokens(const std::string& key) const {
    std::vector<std::string> t;
    std::istringstream s(field(key).rest);
    for (std::string w; s >> w;) t.push_back(w);
    return t;
  }
  double toNumber(const std::string& key, const std::string& v) const {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') bad(key, "not a number: '" + v + "'");
    return x;
  }
  static bool unquote(const std::string& r, std::size_t& at, std::string& out) {
    if (at >= r.size() || r[at] != '"') return false;
    for (++at; at < r.size(); ++at) {
      const char c = r[at];
      if (c == '"') {
        ++at;
        return true;
      }
      if (c == '\\') {
        if (++at >= r.size()) return false;
        out += r[at] == 'n' ? '\n' : r[at];
      } else {
        out += c;
      }
    }
    return false;
  }
  std::string source_;
  std::map<std::string, Field> fields_;
};

void writePlan(Out& o, const mission::MissionPlan& p) {
  o.str("plan.id", p.plan_id);
  o.u64("plan.version", p.version);
  o.num("plan.time_budget_s", p.time_budget_s);
  o.num("plan.max_speed_m_s", p.max_speed_m_s);
  o.num("plan.takeoff_height_m", p.takeoff_height_m);
  const auto& e = p.exploration;
  o.i64("plan.exploration.n_neighbours", e.n_neighbours);
  o.num("plan.exploration.known_radius_m", e.known_radius_m);
  o.num("plan.exploration.fov_h_rad", e.fov_h_rad);
  o.num("plan.exploration.height_band_m", e.height_band_m);
  o.num("plan.exploration.w_angle", e.w_angle);
  o.num("plan.exploration.w_height", e.w_height);
  o.num("plan.exploration.w_distance", e.w_distance);
  o.flag("plan.exploration.stop_and_plan", e.stop_and_plan);
  o.num("plan.exploration.stop_planning_s", e.stop_planning_s);
  o.num("plan.exploration.stop_segment_m", e.stop_segment_m);
  o.str("plan.exploration.strategy", e.strategy);
  o.num("plan.battery_reserve_frac", p.battery_reserve_frac);
  o.flag("plan.home_at_start", p.home_at_start);
  o.vec3("plan.home_W", p.home_W);
  o.flag("plan.geofence.enabled", p.geofence.enabled);
  o.vec3("plan.geofence.min_W", p.geofence.min_W);
  o.vec3("plan.geofence.max_W", p.geofence.max_W);
  o.str("plan.world", p.world);
  o.str("plan.vehicle", p.vehicle);
  o.u64("plan.trajectory.count", p.trajectory.size());
  for (std::size_t i = 0; i < p.trajectory.size(); ++i) {
    const auto& t = p.trajectory[i];
    o.raw("plan.trajectory." + std::to_string(i), Out::number(t.t_s) + " " + Out::number(t.p_H.x()) + " " +
                                                        Out::number(t.p_H.y()) + " " + Out::number(t.p_H.z()) + " " +
                                                        (t.has_yaw ? "1 " : "0 ") + Out::number(t.yaw_rad));
  }
}

mission::MissionPlan readPlan(const In& in) {
  mission::MissionPlan p;
  p.plan_id = in.str("plan.id");
  p.version = in.u32("plan.version");
  p.time_budget_s = in.num("plan.time_budget_s");
  p.max_speed_m_s = in.num("plan.max_speed_m_s");
  p.takeoff_height_m = in.num("plan.takeoff_height_m");
  auto& e = p.exploration;
  e.n_neighbours = static_cast<int>(in.i64("plan.exploration.n_neighbours"));
  e.known_radius_m = in.num("plan.exploration.known_radius_m");
  e.fov_h_rad = in.num("plan.exploration.fov_h_rad");
  e.height_band_m = in.num("plan.exploration.height_band_m");
  e.w_angle = in.num("plan.exploration.w_angle");
  e.w_height = in.num("plan.exploration.w_height");
  e.w_distance = in.num("plan.exploration.w_distance");
  e.stop_and_plan = in.flag("plan.exploration.stop_and_plan");
  e.stop_planning_s = in.num("plan.exploration.stop_planning_s");
  e.stop_segment_m = in.num("plan.exploration.stop_segment_m");
  e.strategy = in.str("plan.exploration.strategy");
  p.battery_reserve_frac = in.num("plan.battery_reserve_frac");
  p.home_at_start = in.flag("plan.home_at_start");
  p.home_W = in.vec3("plan.home_W");
  p.geofence.enabled = in.flag("plan.geofence.enabled");
  p.geofence.min_W = in.vec3("plan.geofence.min_W");
  p.geofence.max_W = in.vec3("plan.geofence.max_W");
  p.world = in.str("plan.world");
  p.vehicle = in.str("plan.vehicle");
  const auto n = in.u64("plan.trajectory.count");
  if (n > 1000000) in.bad("plan.trajectory.count", "implausibly many points");
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::string key = "plan.trajectory." + std::to_string(i);
    const auto v = in.nums(key);
    if (v.size() != 6 || (v[4] != 0.0 && v[4] != 1.0)) in.bad(key, "expected t x y z has_yaw yaw");
    mission::TrajectoryPoint t;
    t.t_s = v[0];
    t.p_H = Eigen::Vector3d(v[1], v[2], v[3]);
    t.has_yaw = v[4] == 1.0;
    t.yaw_rad = v[5];
    p.trajectory.push_back(t);
  }
  return p;
}

std::string joinNumbers(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + Out::number(v[i]);
  return s.empty() ? "-" : s;
}

std::string readAll(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  if (!ok) return {};
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string hex16(std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016" PRIx64, v);
  return b;
}

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t h) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string formatCheckpoint(const Checkpoint& cp) {
  Out o;
  o.text = std::string(kMagic) + " " + std::to_string(Checkpoint::kFormat) + "\n";
  o.u64("number", cp.number);
  o.num("t_s", cp.t_s);
  o.str("reason", cp.reason);
  const auto& ex = cp.stack.executive;
  const auto& su = ex.supervisor;
  o.flag("plan.has", su.has_plan);
  if (su.has_plan) writePlan(o, su.plan);
  o.phase("supervisor.phase", su.phase);
  o.phase("supervisor.resume_phase", su.resume_phase);
  o.phase("supervisor.failsafe_from", su.failsafe_from);
  o.num("supervisor.mission_start_t_s", su.mission_start_t_s);
  o.num("supervisor.mission_time_s", su.mission_time_s);
  o.num("supervisor.last_transition_t_s", su.last_transition_t_s);
  o.str("supervisor.last_reason", su.last_reason);
  o.vec3("supervisor.home_W", su.home_W);
  o.num("supervisor.unhealthy_since_t_s", su.unhealthy_since_t_s);
  o.num("supervisor.no_frontier_since_t_s", su.no_frontier_since_t_s);
  o.num("supervisor.link_lost_since_t_s", su.link_lost_since_t_s);
  o.flag("supervisor.aborted_down", su.aborted_down);
  o.flag("supervisor.landing_at_home", su.landing_at_home);
  o.num("supervisor.capacity_J", su.capacity_J);
  const auto& re = ex.return_energy;
  o.num("energy.plan_speed_m_s", re.plan_speed_m_s);
  o.num("energy.power_sum", re.power_sum);
  o.num("energy.power_weight", re.power_weight);
  o.num("energy.speed_sum", re.speed_sum);
  o.num("energy.speed_weight", re.speed_weight);
  o.num("energy.power_t_s", re.power_t_s);
  o.num("energy.speed_t_s", re.speed_t_s);
  o.flag("energy.has_power_t", re.has_power_t);
  o.flag("energy.has_speed_t", re.has_speed_t);
  o.num("battery.t_s", ex.battery.t_s);
  o.num("battery.soc", ex.battery.soc);
  o.num("battery.energy_used_J", ex.battery.energy_used_J);
  o.num("battery.capacity_J", ex.battery.capacity_J);
  o.num("battery.power_W", ex.battery.power_W);
  o.vec3("executive.start_W", ex.start_W);
  o.num("executive.start_yaw", ex.start_yaw);
  o.flag("executive.started", ex.started);
  o.flag("executive.airborne_seen", ex.airborne_seen);
  o.vec3("executive.hold_W", ex.hold_W);
  o.flag("executive.holding", ex.holding);
  o.num("executive.yaw_hold", ex.yaw_hold);
  o.flag("executive.landed", ex.landed);
  o.flag("executive.landing_align", ex.landing_align);
  o.num("executive.landing_align_since_t_s", ex.landing_align_since_t_s);
  o.u64("executive.repositions", ex.repositions);
  o.goal("executive.following", ex.following);
  o.flag("executive.has_reposition_goal", ex.has_reposition_goal);
  o.vec3("executive.last_reposition_goal_W", ex.last_reposition_goal_W);
  o.num("executive.last_energy_to_home_J", ex.last_energy_to_home_J);
  o.num("executive.trajectory_tau_s", ex.trajectory_tau_s);
  o.raw("executive.trajectory_yaw_rad", joinNumbers(ex.trajectory_yaw_rad));
  o.flag("exploration.has", ex.has_exploration);
  o.goal("exploration.kind", ex.exploration_kind);
  o.vec3("exploration.goal_W", ex.exploration_goal_W);
  o.flag("exploration.no_reachable_frontier", ex.no_reachable_frontier);
  o.u64("exploration.frontiers_direct", ex.frontiers_direct);
  o.u64("exploration.frontiers_indirect", ex.frontiers_indirect);
  o.num("exploration.explored_volume_m3", ex.explored_volume_m3);
  o.num("exploration.home_path_length_m", ex.home_path_length_m);
  o.num("record.explore_time_s", cp.stack.record.explore_time_s);
  o.num("record.near_hover_time_s", cp.stack.record.near_hover_time_s);
  o.u64("record.rejected_samples", cp.stack.record.rejected_samples);
  o.u64("gate.refused", cp.gate.refused);
  o.u64("gate.replays", cp.gate.replays);
  o.u64("gate.stale", cp.gate.stale);
  o.u64("gate.issuers", cp.gate.last_sequence.size());
  std::size_t i = 0;
  for (const auto& [issuer, seq] : cp.gate.last_sequence)
    o.raw("gate.issuer." + std::to_string(i++), Out::quote(issuer) + " " + std::to_string(seq));
  const auto& on = cp.onboard;
  o.num("onboard.control_gap_max_s", on.control_gap_max_s);
  o.u64("onboard.control_gaps", on.control_gaps);
  o.u64("onboard.scans_not_mapped", on.scans_not_mapped);
  o.u64("onboard.stalled_goals", on.stalled_goals);
  o.flag("onboard.end_reported", on.end_reported);
  o.u64("onboard.rejected_kinds", on.rejected_by_kind.size());
  i = 0;
  for (const auto& [kind, n] : on.rejected_by_kind)
    o.raw("onboard.rejected_kind." + std::to_string(i++), Out::quote(kind) + " " + std::to_string(n));
  o.num("recorder.next_map_t_s", cp.recorder.next_map_t_s);
  o.flag("recorder.snapshots_on", cp.recorder.snapshots_on);
  o.num("recorder.start_t_s", cp.recorder.start_t_s);
  o.i64("recorder.next_snapshot", cp.recorder.next_snapshot);
  o.u64("seq.last_status", cp.last_status_seq);
  o.u64("seq.last_event", cp.last_event_seq);
  o.str("map.file", cp.map_file);
  o.u64("map.bytes", cp.map_bytes);
  o.raw("map.checksum", hex16(cp.map_checksum));
  return o.text + "checksum " + hex16(fnv1a64(o.text)) + "\n";
}

Checkpoint parseCheckpoint(const std::string& text, const std::string& source) {
  const auto fail = [&](const std::string& why) -> CheckpointError {
    return CheckpointError("checkpoint " + source + ": " + why);
  };
  // The checksum line last: everything before it is what it sums.
  if (text.empty()) throw fail("empty file");
  if (text.back() != '\n') throw fail("truncated (no end of line after the last line)");
  const auto last = text.rfind('\n', text.size() - 2);
  const std::string body = last == std::string::npos ? "" : text.substr(0, last + 1);
  const std::string tail = text.substr(body.size(), text.size() - body.size() - 1);
  if (tail.rfind("checksum ", 0) != 0) throw fail("truncated or damaged (no checksum line at the end)");
  if (tail.substr(9) != hex16(fnv1a64(body)))
    throw fail("damaged: checksum " + tail.substr(9) + " does not match its content (" + hex16(fnv1a64(body)) + ")");
  const auto nl = body.find('\n');
  const std::string head = body.substr(0, nl);
  if (head != std::string(kMagic) + " " + std::to_string(Checkpoint::kFormat))
    throw fail("not a flight checkpoint of format " + std::to_string(Checkpoint::kFormat) + " (first line '" + head +
               "')");
  const In in(body.substr(nl + 1), source);

  Checkpoint cp;
  cp.number = in.u64("number");
  cp.t_s = in.num("t_s");
  cp.reason = in.str("reason");
  auto& ex = cp.stack.executive;
  auto& su = ex.supervisor;
  su.has_plan = in.flag("plan.has");
  if (su.has_plan) su.plan = readPlan(in);
  su.phase = in.phase("supervisor.phase");
  su.resume_phase = in.phase("supervisor.resume_phase");
  su.failsafe_from = in.phase("supervisor.failsafe_from");
  su.mission_start_t_s = in.num("supervisor.mission_start_t_s");
  su.mission_time_s = in.num("supervisor.mission_time_s");
  su.last_transition_t_s = in.num("supervisor.last_transition_t_s");
  su.last_reason = in.str("supervisor.last_reason");
  su.home_W = in.vec3("supervisor.home_W");
  su.unhealthy_since_t_s = in.num("supervisor.unhealthy_since_t_s");
  su.no_frontier_since_t_s = in.num("supervisor.no_frontier_since_t_s");
  su.link_lost_since_t_s = in.num("supervisor.link_lost_since_t_s");
  su.aborted_down = in.flag("supervisor.aborted_down");
  su.landing_at_home = in.flag("supervisor.landing_at_home");
  su.capacity_J = in.num("supervisor.capacity_J");
  auto& re = ex.return_energy;
  re.plan_speed_m_s = in.num("energy.plan_speed_m_s");
  re.power_sum = in.num("energy.power_sum");
  re.power_weight = in.num("energy.power_weight");
  re.speed_sum = in.num("energy.speed_sum");
  re.speed_weight = in.num("energy.speed_weight");
  re.power_t_s = in.num("energy.power_t_s");
  re.speed_t_s = in.num("energy.speed_t_s");
  re.has_power_t = in.flag("energy.has_power_t");
  re.has_speed_t = in.flag("energy.has_speed_t");
  ex.battery.t_s = in.num("battery.t_s");
  ex.battery.soc = in.num("battery.soc");
  ex.battery.energy_used_J = in.num("battery.energy_used_J");
  ex.battery.capacity_J = in.num("battery.capacity_J");
  ex.battery.power_W = in.num("battery.power_W");
  ex.start_W = in.vec3("executive.start_W");
  ex.start_yaw = in.num("executive.start_yaw");
  ex.started = in.flag("executive.started");
  ex.airborne_seen = in.flag("executive.airborne_seen");
  ex.hold_W = in.vec3("executive.hold_W");
  ex.holding = in.flag("executive.holding");
  ex.yaw_hold = in.num("executive.yaw_hold");
  ex.landed = in.flag("executive.landed");
  ex.landing_align = in.flag("executive.landing_align");
  ex.landing_align_since_t_s = in.num("executive.landing_align_since_t_s");
  ex.repositions = in.u64("executive.repositions");
  ex.following = in.goal("executive.following");
  ex.has_reposition_goal = in.flag("executive.has_reposition_goal");
  ex.last_reposition_goal_W = in.vec3("executive.last_reposition_goal_W");
  ex.last_energy_to_home_J = in.num("executive.last_energy_to_home_J");
  ex.trajectory_tau_s = in.num("executive.trajectory_tau_s");
  ex.trajectory_yaw_rad = in.nums("executive.trajectory_yaw_rad");
  ex.has_exploration = in.flag("exploration.has");
  ex.exploration_kind = in.goal("exploration.kind");
  ex.exploration_goal_W = in.vec3("exploration.goal_W");
  ex.no_reachable_frontier = in.flag("exploration.no_reachable_frontier");
  ex.frontiers_direct = in.u64("exploration.frontiers_direct");
  ex.frontiers_indirect = in.u64("exploration.frontiers_indirect");
  ex.explored_volume_m3 = in.num("exploration.explored_volume_m3");
  ex.home_path_length_m = in.num("exploration.home_path_length_m");
  cp.stack.record.explore_time_s = in.num("record.explore_time_s");
  cp.stack.record.near_hover_time_s = in.num("record.near_hover_time_s");
  cp.stack.record.rejected_samples = in.u64("record.rejected_samples");
  cp.gate.refused = in.u64("gate.refused");
  cp.gate.replays = in.u64("gate.replays");
  cp.gate.stale = in.u64("gate.stale");
  const auto issuers = in.u64("gate.issuers");
  if (issuers > mission::CommandGate::kMaxIssuers) in.bad("gate.issuers", "more than the gate keeps");
  for (std::uint64_t k = 0; k < issuers; ++k) cp.gate.last_sequence.insert(in.named("gate.issuer." + std::to_string(k)));
  auto& on = cp.onboard;
  on.control_gap_max_s = in.num("onboard.control_gap_max_s");
  on.control_gaps = in.u64("onboard.control_gaps");
  on.scans_not_mapped = in.u64("onboard.scans_not_mapped");
  on.stalled_goals = in.u64("onboard.stalled_goals");
  on.end_reported = in.flag("onboard.end_reported");
  const auto kinds = in.u64("onboard.rejected_kinds");
  if (kinds > 100000) in.bad("onboard.rejected_kinds", "implausibly many");
  for (std::uint64_t k = 0; k < kinds; ++k)
    on.rejected_by_kind.insert(in.named("onboard.rejected_kind." + std::to_string(k)));
  cp.recorder.next_map_t_s = in.num("recorder.next_map_t_s");
  cp.recorder.snapshots_on = in.flag("recorder.snapshots_on");
  cp.recorder.start_t_s = in.num("recorder.start_t_s");
  cp.recorder.next_snapshot = static_cast<long>(in.i64("recorder.next_snapshot"));
  cp.last_status_seq = in.u32("seq.last_status");
  cp.last_event_seq = in.u32("seq.last_event");
  cp.map_file = in.str("map.file");
  cp.map_bytes = in.u64("map.bytes");
  cp.map_checksum = in.hex("map.checksum");
  return cp;
}

// ---- files --------------------------------------------------------------------

bool syncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw CheckpointError("cannot write " + tmp + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw CheckpointError("cannot write " + tmp + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw CheckpointError("cannot sync " + tmp + ": " + why);
  }
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw CheckpointError("cannot rename " + tmp + " to " + path + ": " + std::strerror(errno));
  syncPath(fs::path(path).parent_path().string());
}

CheckpointStore::CheckpointStore(const std::string& log_dir) : dir_((fs::path(log_dir) / kFolder).string()) {}

std::string CheckpointStore::statePath() const { return (fs::path(dir_) / kStateFile).string(); }

void CheckpointStore::write(Checkpoint cp, const std::function<bool(const std::string& path)>& write_map) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw CheckpointError("cannot create " + dir_ + ": " + ec.message());
  cp.number = next_number_;
  cp.map_file.clear();
  cp.map_bytes = cp.map_checksum = 0;
  if (write_map) {
    char name[32];
    std::snprintf(name, sizeof name, "map-%06llu.bt", static_cast<unsigned long long>(cp.number));
    const std::string path = (fs::path(dir_) / name).string(), tmp = path + ".tmp";
    if (!write_map(tmp)) {
      fs::remove(tmp, ec);
      throw CheckpointError("cannot write the map " + tmp);
    }
    bool ok = false;
    const std::string bytes = readAll(tmp, ok);
    if (!ok || !syncPath(tmp)) throw CheckpointError("cannot read back and sync the map " + tmp);
    fs::rename(tmp, path, ec);
    if (ec) throw CheckpointError("cannot rename " + tmp + " to " + path + ": " + ec.message());
    cp.map_file = name;
    cp.map_bytes = bytes.size();
    cp.map_checksum = fnv1a64(bytes);
  }
  writeFileAtomically(statePath(), formatCheckpoint(cp));
  ++next_number_;
  // The maps no checkpoint names any more (and temporary files of a write
  // that did not finish).
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string n = e.path().filename().string();
    const bool old_map = n.rfind("map-", 0) == 0 && n != cp.map_file;
    if (old_map) fs::remove(e.path(), ec);
  }
}

LoadedCheckpoint CheckpointStore::read() const {
  const std::string path = statePath();
  if (!fs::exists(path))
    throw CheckpointError("no checkpoint: " + path + " does not exist (the flight writes one when a plan is "
                          "accepted, at each phase change and every few seconds of a mission)");
  bool ok = false;
  const std::string text = readAll(path, ok);
  if (!ok) throw CheckpointError("cannot read the checkpoint " + path);
  LoadedCheckpoint out;
  out.checkpoint = parseCheckpoint(text, path);
  const Checkpoint& cp = out.checkpoint;
  if (cp.map_file.empty()) return out;
  if (cp.map_file.find('/') != std::string::npos || cp.map_file == ".." || cp.map_file == ".")
    throw CheckpointError("checkpoint " + path + ": map file '" + cp.map_file + "' is not a name in its folder");
  out.map_path = (fs::path(dir_) / cp.map_file).string();
  const std::string bytes = readAll(out.map_path, ok);
  if (!ok) throw CheckpointError("checkpoint " + path + ": its map " + out.map_path + " is missing");
  if (bytes.size() != cp.map_bytes || fnv1a64(bytes) != cp.map_checksum)
    throw CheckpointError("checkpoint " + path + ": its map " + out.map_path + " is damaged (" +
                          std::to_string(bytes.size()) + " bytes, checksum " + hex16(fnv1a64(bytes)) + "; expected " +
                          std::to_string(cp.map_bytes) + " bytes, checksum " + hex16(cp.map_checksum) + ")");
  return out;
}

}  // namespace mcq::onboard
