#pragma once
// Where the exploration job runs. The onboard layer never starts a thread:
// the flight process gives it a runner with a worker thread (the vehicle
// plans while it flies), unit tests give it InlineJobRunner (the job runs
// inside start(), so a test is one thread and repeatable). Either way a
// result takes effect at the same simulated time (exploration_stage.hpp), so
// the runner changes how long a lockstep step waits, never what is flown.

#include <functional>

namespace mcq::onboard {

class JobRunner {
 public:
  virtual ~JobRunner() = default;
  // Starts `job`; only when done() (one job at a time).
  virtual void start(std::function<void()> job) = 0;
  // The last job started has finished (true before any).
  virtual bool done() const = 0;
  // Blocks until done(). What the job wrote is visible to the caller after it.
  virtual void wait() = 0;
};

// Runs the job at once on the caller's thread.
class InlineJobRunner final : public JobRunner {
 public:
  void start(std::function<void()> job) override { job(); }
  bool done() const override { return true; }
  void wait() override {}
};

}  // namespace mcq::onboard
