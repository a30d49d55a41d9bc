#pragma once
// The exploration job's thread: one persistent worker that runs the job the
// onboard layer starts (onboard::ExplorationStage decides when its result
// takes effect; starting a thread per scan costs ~1 ms here).

#include <condition_variable>
#include <ctime>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

#include "onboard/job_runner.hpp"

namespace mcq::flight {

class ThreadJobRunner final : public onboard::JobRunner {
 public:
  ThreadJobRunner() : thread_([this] { loop(); }) {}
  ~ThreadJobRunner() override {
    {
      std::lock_guard<std::mutex> lock(m_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  ThreadJobRunner(const ThreadJobRunner&) = delete;
  ThreadJobRunner& operator=(const ThreadJobRunner&) = delete;

  void start(std::function<void()> job) override {
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = std::move(job);
      pending_ = true;
    }
    cv_.notify_all();
  }
  bool done() const override {
    std::lock_guard<std::mutex> lock(m_);
    return !pending_;
  }
  void wait() override {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [this] { return !pending_; });
  }

  // CPU time of the calling thread, s (the job's stopwatch: on a loaded
  // machine wall time mostly measures waiting for a core).
  static double threadCpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      cv_.wait(lock, [this] { return quit_ || (pending_ && job_); });
      if (quit_) return;
      auto job = std::move(job_);
      job_ = nullptr;
      lock.unlock();
      job();
      lock.lock();
      pending_ = false;  // under the lock: what the job wrote is visible to wait()/done()
      cv_.notify_all();
    }
  }

  mutable std::mutex m_;
  std::condition_variable cv_;
  std::function<void()> job_;
  bool pending_ = false;  // started and not finished
  bool quit_ = false;
  std::thread thread_;
};

}  // namespace mcq::flight
