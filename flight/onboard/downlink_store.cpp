#include "onboard/downlink_store.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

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
double asStamped(double t_s) { return static_cast<double>(std::llround(t_s * 1e9)) * 1e-9; }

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

DownlinkStore::DownlinkStore(DownlinkStoreConfig config) : config_(std::move(config)) {
  if (config_.max_statuses == 0 || config_.max_events == 0)
    throw std::invalid_argument("downlink store: capacities must be > 0");
  if (config_.log_dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(config_.log_dir, ec);
  const std::string path = config_.log_dir + "/" + kStatusLog;
  log_.open(path);
  if (!log_) throw std::runtime_error("cannot write " + path);
  log_ << "seq,t_s,phase,mission_time_s,x_m,y_m,z_m,battery_soc,explored_volume_m3\n";
  log_.flush();
}

std::uint32_t DownlinkStore::addStatus(const autonomy::FlightStatus& s, std::uint64_t refused_commands) {
  const std::uint32_t seq = next_status_++;
  if (status_.size() == config_.max_statuses) status_.pop_front();
  status_.push_back({seq, s, refused_commands});
  if (log_.is_open()) {
    const auto& p = s.estimate.p_W;
    log_ << seq << ',' << num(asStamped(s.t_s)) << ',' << mission::toString(s.phase) << ','
         << num(s.mission_time_s) << ',' << num(p.x()) << ',' << num(p.y()) << ',' << num(p.z()) << ','
         << num(s.battery.soc) << ',' << num(s.explored_volume_m3) << '\n';
    log_.flush();
  }
  return seq;
}

std::uint32_t DownlinkStore::addEvent(double t_s, const std::string& code, const std::string& text, bool warning) {
  const std::uint32_t seq = next_event_++;
  if (events_.size() == config_.max_events) events_.pop_front();
  events_.push_back({seq, t_s, code, text, warning});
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
