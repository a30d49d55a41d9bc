#include "mission/ground_link.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mcq::mission {

namespace {
// Stamps are whole nanoseconds on the simulator's step grid: a nanosecond of
// tolerance keeps 5.000000001 from being later than 5.
constexpr double kTol_s = 1e-9;
}  // namespace

void GroundLinkConfig::validate() const {
  if (!std::isfinite(lost_after_s) || lost_after_s <= 0.0)
    throw std::invalid_argument("ground_link.lost_after_s: must be > 0");
  if (!std::isfinite(home_after_s) || home_after_s < 0.0)
    throw std::invalid_argument("ground_link.home_after_s: must be >= 0");
}

GroundLinkWatch::GroundLinkWatch(GroundLinkConfig config) : config_(config) { config_.validate(); }

void GroundLinkWatch::onHeartbeat(double echo_t_s) {
  if (!std::isfinite(echo_t_s)) return;
  if (!heard_) {
    heard_ = true;
    if (running_) armed_ = true;  // first heard after the start: watched from now on
  }
  proof_s_ = std::max(proof_s_, echo_t_s);
}

void GroundLinkWatch::missionStarted(double t_s) {
  running_ = true;
  armed_ = heard_;
  lost_ = false;
  home_sent_ = false;
  proof_s_ = std::max(proof_s_, t_s);
}

bool GroundLinkWatch::lossDue(double t_s) const {
  return armed_ && !lost_ && t_s - proof_s_ > config_.lost_after_s + kTol_s;
}

GroundLinkWatch::Update GroundLinkWatch::update(double t_s) {
  Update u;
  if (!armed_) return u;
  u.silent_s = std::max(0.0, t_s - proof_s_);
  const bool silent = t_s - proof_s_ > config_.lost_after_s + kTol_s;
  if (!lost_ && silent) {
    lost_ = true;
    lost_at_s_ = t_s;
    home_sent_ = false;
    ++losses_;
    u.change = Change::Lost;
  } else if (lost_ && !silent) {
    lost_ = false;
    u.change = Change::Restored;
  }
  if (lost_ && config_.home_on_loss && !home_sent_ && t_s - lost_at_s_ + kTol_s >= config_.home_after_s) {
    home_sent_ = true;
    u.turn_home = true;
  }
  return u;
}

const char* toString(GroundLinkWatch::Change c) {
  switch (c) {
    case GroundLinkWatch::Change::None: return "none";
    case GroundLinkWatch::Change::Lost: return "lost";
    case GroundLinkWatch::Change::Restored: return "restored";
  }
  return "?";
}

}  // namespace mcq::mission
