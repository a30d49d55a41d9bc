#include "onboard/downlink_store.hpp"

#include "autonomy/append_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "autonomy/mission_log.hpp"
#include "mission/command.hpp"

namespace mcq::onboard {

namespace {
// The ground's CSV number format (%.10g), and stamps as they travel: whole
// nanoseconds, so a row here reads like the ground's row of the same status.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
// Exact (event stamps are given back as they were sent).
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
double asStamped(double t_s) { return static_cast<double>(std::llround(t_s * 1e9)) * 1e-9; }

constexpr const char* kStatusHeader =
    "seq,t_s,phase,mission_time_s,x_m,y_m,z_m,battery_soc,explored_volume_m3,"
    "vx_m_s,vy_m_s,vz_m_s,yaw_rad,forward_speed_m_s,energy_used_J,power_W,energy_to_home_J,"
    "distance_from_base_m,goal_valid,goal_kind,goal_x_m,goal_y_m,goal_z_m,frontiers_direct,"
    "frontiers_indirect,repositions,rejected_samples,near_hover_frac,time_budget_s,plan_id,"
    "plan_version,refused_commands,reason\n";
constexpr std::size_t kStatusColumns = 33;
constexpr const char* kEventHeader = "seq,t_s,severity,code,text\n";

// One CSV line into fields (quotes, doubled quotes; no line breaks in fields).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f(1);
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      f.back() += '"';
      ++i;
    } else if (c == '"') {
      q = !q;
    } else if (c == ',' && !q) {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}
bool toDouble(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0';
}
bool toU64(const std::string& s, std::uint64_t& v) {
  char* end = nullptr;
  if (s.empty() || s[0] == '-') return false;
  v = std::strtoull(s.c_str(), &end, 10);
  return *end == '\0';
}

// Opens a log to append (a restart) or afresh with its header. A row cut
// short by the end of the earlier process is ended first, so the next row
// starts a line of its own (the reader skips the short one).
void openLog(std::ofstream& out, const std::string& path, const char* header, bool resume) {
  bool had = false;
  if (resume)
    had = autonomy::openToAppend(out, path);
  else
    out.open(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path);
  if (!had) out << header;
  out.flush();
}

template <class Deque>
auto range(const Deque& d, std::uint32_t first, std::uint32_t last, std::size_t max_count) {
  std::vector<const typename Deque::value_type*> out;
  if (d.empty() || last < first) return out;
  // Seqs are consecutive: the index of seq s is s - front.seq.
  const std::uint32_t front = d.front().seq;
  const std::uint32_t from = std::max(first, front);
  for (std::uint64_t s = from; s <= last && s - front < d.size() && out.size() < max_count; ++s)
    out.push_back(&d[static_cast<std::size_t>(s - front)]);
  return out;
}
}  // namespace

std::string statusLogRow(const StoredStatus& st) {
  const auto& s = st.status;
  const auto& p = s.estimate.p_W;
  const auto& v = s.estimate.v_W;
  std::string r = std::to_string(st.seq) + ',' + num(asStamped(s.t_s)) + ',' + mission::toString(s.phase) + ',' +
                  num(s.mission_time_s) + ',' + num(p.x()) + ',' + num(p.y()) + ',' + num(p.z()) + ',' +
                  num(s.battery.soc) + ',' + num(s.explored_volume_m3);
  for (double x : {v.x(), v.y(), v.z(), s.yaw_rad, s.forward_speed_m_s, s.battery.energy_used_J, s.battery.power_W,
                   s.energy_to_home_J, s.distance_from_base_m})
    r += ',' + num(x);
  r += std::string(",") + (s.goal_valid ? "1" : "0") + ',' + autonomy::toString(s.goal_kind);
  for (double x : {s.goal_W.x(), s.goal_W.y(), s.goal_W.z()}) r += ',' + num(x);
  r += ',' + std::to_string(s.frontiers_direct) + ',' + std::to_string(s.frontiers_indirect) + ',' +
       std::to_string(s.repositions) + ',' + std::to_string(s.rejected_samples) + ',' + num(s.near_hover_frac) + ',' +
       num(s.time_budget_s) + ',' + autonomy::csvQuote(s.plan_id) + ',' + std::to_string(s.plan_version) + ',' +
       std::to_string(st.refused_commands) + ',' + autonomy::csvQuote(s.reason);
  return r;
}

bool parseStatusLogRow(const std::string& line, StoredStatus& st) {
  const auto f = fields(line);
  if (f.size() != kStatusColumns) return false;
  std::uint64_t u = 0;
  if (!toU64(f[0], u) || u == 0 || u > 0xffffffffull) return false;
  st = StoredStatus{};
  st.seq = static_cast<std::uint32_t>(u);
  auto& s = st.status;
  const auto phase = mission::parsePhase(f[2]);
  if (!phase) return false;
  s.phase = *phase;
  double d[9];
  const int at[9] = {1, 3, 4, 5, 6, 7, 8, 9, 10};
  for (int i = 0; i < 9; ++i)
    if (!toDouble(f[static_cast<std::size_t>(at[i])], d[i])) return false;
  s.t_s = d[0];
  s.mission_time_s = d[1];
  s.estimate.t_s = d[0];
  s.estimate.p_W = Eigen::Vector3d(d[2], d[3], d[4]);
  s.battery.soc = d[5];
  s.explored_volume_m3 = d[6];
  double e[9];
  for (int i = 0; i < 9; ++i)
    if (!toDouble(f[static_cast<std::size_t>(9 + i)], e[i])) return false;
  s.estimate.v_W = Eigen::Vector3d(e[0], e[1], e[2]);
  s.yaw_rad = e[3];
  s.forward_speed_m_s = e[4];
  s.battery.energy_used_J = e[5];
  s.battery.power_W = e[6];
  s.energy_to_home_J = e[7];
  s.distance_from_base_m = e[8];
  if (f[18] != "0" && f[18] != "1") return false;
  s.goal_valid = f[18] == "1";
  bool kind_ok = false;
  for (auto k : {autonomy::GoalKind::None, autonomy::GoalKind::Direct, autonomy::GoalKind::Reposition,
                 autonomy::GoalKind::Home})
    if (f[19] == autonomy::toString(k)) {
      s.goal_kind = k;
      kind_ok = true;
    }
  if (!kind_ok) return false;
  double g[3];
  for (int i = 0; i < 3; ++i)
    if (!toDouble(f[static_cast<std::size_t>(20 + i)], g[i])) return false;
  s.goal_W = Eigen::Vector3d(g[0], g[1], g[2]);
  std::uint64_t c[4];
  for (int i = 0; i < 4; ++i)
    if (!toU64(f[static_cast<std::size_t>(23 + i)], c[i])) return false;
  s.frontiers_direct = static_cast<std::size_t>(c[0]);
  s.frontiers_indirect = static_cast<std::size_t>(c[1]);
  s.repositions = c[2];
  s.rejected_samples = c[3];
  if (!toDouble(f[27], s.near_hover_frac) || !toDouble(f[28], s.time_budget_s)) return false;
  s.plan_id = f[29];
  if (!toU64(f[30], u) || u > 0xffffffffull) return false;
  s.plan_version = static_cast<std::uint32_t>(u);
  if (!toU64(f[31], st.refused_commands)) return false;
  s.reason = f[32];
  return true;
}

std::string eventLogRow(const StoredEvent& e) {
  return std::to_string(e.seq) + ',' + exact(e.t_s) + ',' + (e.warning ? "warning" : "info") + ',' +
         autonomy::csvQuote(e.code) + ',' + autonomy::csvQuote(e.text);
}

bool parseEventLogRow(const std::string& line, StoredEvent& e) {
  const auto f = fields(line);
  std::uint64_t u = 0;
  if (f.size() != 5 || !toU64(f[0], u) || u == 0 || u > 0xffffffffull) return false;
  if (f[2] != "warning" && f[2] != "info") return false;
  e = StoredEvent{};
  e.seq = static_cast<std::uint32_t>(u);
  if (!toDouble(f[1], e.t_s)) return false;
  e.warning = f[2] == "warning";
  e.code = f[3];
  e.text = f[4];
  return true;
}

DownlinkStore::DownlinkStore(DownlinkStoreConfig config) : config_(std::move(config)) {
  if (config_.max_statuses == 0 || config_.max_events == 0)
    throw std::invalid_argument("downlink store: capacities must be > 0");
  if (config_.log_dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(config_.log_dir, ec);
  const std::string status_path = config_.log_dir + "/" + kStatusLog;
  const std::string event_path = config_.log_dir + "/" + kEventLog;
  if (config_.resume) reload(status_path, event_path);
  openLog(log_, status_path, kStatusHeader, config_.resume);
  openLog(events_log_, event_path, kEventHeader, config_.resume);
}

void DownlinkStore::reload(const std::string& status_path, const std::string& event_path) {
  // Rows in seq order, each once: a row that is not complete (the end of a
  // process cut it) or out of order is skipped.
  std::string line;
  std::ifstream st(status_path);
  std::getline(st, line);  // header
  while (std::getline(st, line)) {
    StoredStatus s;
    if (!parseStatusLogRow(line, s) || s.seq < next_status_) continue;
    if (s.seq != next_status_) status_.clear();  // a hole: the store holds what follows it
    if (status_.size() == config_.max_statuses) status_.pop_front();
    next_status_ = s.seq + 1;
    status_.push_back(std::move(s));
  }
  std::ifstream ev(event_path);
  std::getline(ev, line);
  while (std::getline(ev, line)) {
    StoredEvent e;
    if (!parseEventLogRow(line, e) || e.seq < next_event_) continue;
    if (e.seq != next_event_) events_.clear();
    if (events_.size() == config_.max_events) events_.pop_front();
    next_event_ = e.seq + 1;
    events_.push_back(std::move(e));
  }
}

void DownlinkStore::continueAfter(std::uint32_t last_status, std::uint32_t last_event) {
  // Seqs are consecutive in the store: after a jump it holds what follows.
  if (last_status + 1 > next_status_) {
    status_.clear();
    next_status_ = last_status + 1;
  }
  if (last_event + 1 > next_event_) {
    events_.clear();
    next_event_ = last_event + 1;
  }
}

std::uint32_t DownlinkStore::addStatus(const autonomy::FlightStatus& s, std::uint64_t refused_commands) {
  const std::uint32_t seq = next_status_++;
  if (status_.size() == config_.max_statuses) status_.pop_front();
  status_.push_back({seq, s, refused_commands});
  if (log_.is_open()) {
    log_ << statusLogRow(status_.back()) << '\n';
    log_.flush();
  }
  return seq;
}

std::uint32_t DownlinkStore::addEvent(double t_s, const std::string& code, const std::string& text, bool warning) {
  const std::uint32_t seq = next_event_++;
  if (events_.size() == config_.max_events) events_.pop_front();
  events_.push_back({seq, t_s, code, text, warning});
  if (events_log_.is_open()) {
    events_log_ << eventLogRow(events_.back()) << '\n';
    events_log_.flush();
  }
  return seq;
}

std::vector<const StoredStatus*> DownlinkStore::statuses(std::uint32_t first, std::uint32_t last,
                                                         std::size_t max_count) const {
  return range(status_, first, last, max_count);
}
std::vector<const StoredEvent*> DownlinkStore::events(std::uint32_t first, std::uint32_t last,
                                                      std::size_t max_count) const {
  return range(events_, first, last, max_count);
}

}  // namespace mcq::onboard
