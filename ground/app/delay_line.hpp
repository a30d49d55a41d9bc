#pragma once
// The schedule of the link's delay line (mcq_link_delay, docs/ground-link.md):
// packets held by the kernel (NFQUEUE) come in with their queue id and the
// time they came; each is dropped at once with probability `loss`, or let go
// `delay_s` later. Every packet is held for the same time, so they leave in
// the order they came, and letting go of packet n lets go of every packet
// before it (the kernel's batch verdict). No kernel, no clock: the caller
// passes its seconds.
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <utility>

namespace mcq::ground::app {

class DelayLine {
 public:
  struct Config {
    double delay_s = 0.0;    // one way, >= 0
    double loss = 0.0;       // 0 .. 1
    std::uint64_t seed = 1;  // of the loss draws
  };
  struct Stats {
    std::uint64_t packets = 0, dropped = 0, released = 0;
    std::size_t most_held = 0;
  };

  explicit DelayLine(Config config) : config_(config), rng_(config.seed), lose_(clampLoss(config.loss)) {
    if (!(config_.delay_s >= 0.0) || config_.delay_s > 3600.0)
      throw std::invalid_argument("delay line: the delay must be 0 to 3600 s");
  }

  // A packet came at t_s. False: drop it now (the loss); true: it is held.
  bool arrived(std::uint32_t id, double t_s) {
    ++stats_.packets;
    if (config_.loss > 0.0 && lose_(rng_)) {
      ++stats_.dropped;
      return false;
    }
    held_.emplace_back(id, t_s);
    if (held_.size() > stats_.most_held) stats_.most_held = held_.size();
    return true;
  }

  // The newest id due at now_s (every id held up to it is let go), or nullopt.
  std::optional<std::uint32_t> due(double now_s) {
    std::optional<std::uint32_t> last;
    while (!held_.empty() && held_.front().second + config_.delay_s <= now_s) {
      last = held_.front().first;
      held_.pop_front();
      ++stats_.released;
    }
    return last;
  }

  // When the next held packet is due; +inf when none is held.
  double nextDue_s() const {
    return held_.empty() ? std::numeric_limits<double>::infinity() : held_.front().second + config_.delay_s;
  }

  std::size_t held() const { return held_.size(); }
  const Stats& stats() const { return stats_; }
  const Config& config() const { return config_; }

 private:
  static double clampLoss(double loss) {
    if (!(loss >= 0.0) || loss > 1.0) throw std::invalid_argument("delay line: the loss must be 0 to 1");
    return loss;
  }
  Config config_;
  std::mt19937_64 rng_;
  std::bernoulli_distribution lose_;
  std::deque<std::pair<std::uint32_t, double>> held_;
  Stats stats_;
};

}  // namespace mcq::ground::app
