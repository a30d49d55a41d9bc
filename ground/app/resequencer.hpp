#pragma once
// Puts numbered samples back in order for the recorder and finds what is
// missing (store and forward, docs/ground-link.md). Samples come with their
// sequence number (1, 2, ...): live ones as they arrive, old ones from the
// flight's store. Each sample is handed on exactly once and in order; a
// sample already handed on (or buffered) is a duplicate and dropped. A gap,
// the seqs below the first buffered sample not yet had, is what the caller
// asks the flight for (again every retry_s while it stays open); the flight
// may say it no longer holds some (storedFrom), or the gap may stay open
// longer than give_up_s: then it is skipped, and the caller records the loss.
// No DDS; the caller passes its clock's seconds.
#include <cstdint>
#include <map>
#include <optional>
#include <utility>

namespace mcq::ground::app {

struct SeqGap {
  std::uint32_t first = 0, last = 0;  // inclusive
};

struct ResequencerConfig {
  double retry_s = 2.0;     // ask again for an open gap after this long
  double give_up_s = 15.0;  // skip a gap open this long
};

template <class T>
class Resequencer {
 public:
  explicit Resequencer(ResequencerConfig config = {}) : config_(config) {}

  // False: a duplicate (already handed on or buffered) or seq 0, dropped.
  bool add(std::uint32_t seq, T sample) {
    if (seq == 0 || seq < next_) return false;
    return buffer_.emplace(seq, std::move(sample)).second;
  }

  // Hands the in-order samples to f, in order.
  template <class F>
  void drain(F&& f) {
    while (!buffer_.empty() && buffer_.begin()->first == next_) {
      f(buffer_.begin()->second);
      buffer_.erase(buffer_.begin());
      ++next_;
      asked_ = false;
      opened_ = false;
    }
  }

  // The open gap, if any.
  std::optional<SeqGap> gap() const {
    if (buffer_.empty() || buffer_.begin()->first == next_) return std::nullopt;
    return SeqGap{next_, buffer_.begin()->first - 1};
  }

  // The gap to ask for at now_s: a new one at once, an open one every retry_s.
  std::optional<SeqGap> toRequest(double now_s) {
    const auto g = gap();
    if (!g) return std::nullopt;
    if (!opened_) {
      opened_ = true;
      opened_s_ = now_s;
    }
    if (asked_ && now_s - asked_s_ < config_.retry_s) return std::nullopt;
    asked_ = true;
    asked_s_ = now_s;
    return g;
  }

  // The flight holds nothing older than first_stored: the part of the gap
  // below it is lost (returned), the rest stays to be filled.
  std::optional<SeqGap> storedFrom(std::uint32_t first_stored) {
    const auto g = gap();
    if (!g || first_stored <= next_) return std::nullopt;
    const std::uint32_t to = std::min(first_stored, g->last + 1);
    SeqGap lost{next_, to - 1};
    next_ = to;
    asked_ = false;
    opened_ = false;
    return lost;
  }

  // A gap open for give_up_s is skipped (returned).
  std::optional<SeqGap> giveUp(double now_s) {
    const auto g = gap();
    if (!g || !opened_ || now_s - opened_s_ < config_.give_up_s) return std::nullopt;
    next_ = g->last + 1;
    asked_ = false;
    opened_ = false;
    return g;
  }

  std::uint32_t next() const { return next_; }
  std::size_t buffered() const { return buffer_.size(); }
  // A gap is open or samples wait behind one.
  bool waiting() const { return !buffer_.empty(); }

 private:
  ResequencerConfig config_;
  std::map<std::uint32_t, T> buffer_;
  std::uint32_t next_ = 1;
  bool asked_ = false, opened_ = false;
  double asked_s_ = 0.0, opened_s_ = 0.0;
};

}  // namespace mcq::ground::app
