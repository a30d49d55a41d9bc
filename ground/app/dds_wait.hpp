#pragma once
// Bounded waiting on a DDS node: wake on data (WaitSet) or at the latest every
// poll period (matching is not a WaitSet event here), until a condition holds
// or the deadline passes. Process code only (reads the clock).
#include <algorithm>
#include <chrono>

#include "dds/node.hpp"

namespace mcq::ground::app {

using Clock = std::chrono::steady_clock;

inline Clock::time_point deadlineAfter(double timeout_s) {
  return Clock::now() + std::chrono::microseconds(static_cast<long long>(timeout_s * 1e6));
}

// Calls `done()` after every wake-up; true as soon as it returns true, false
// at the deadline. done() is called at least once.
template <typename Done>
bool waitUntil(dds::Node& node, Clock::time_point deadline, Done&& done,
               std::chrono::milliseconds poll = std::chrono::milliseconds(50)) {
  for (;;) {
    if (done()) return true;
    const auto now = Clock::now();
    if (now >= deadline) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    node.wait(std::max(std::chrono::milliseconds(1), std::min(left, poll)));
  }
}

}  // namespace mcq::ground::app
