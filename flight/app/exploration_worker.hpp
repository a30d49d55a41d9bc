#pragma once
// One persistent worker thread that runs ExplorationPipeline::run() for one
// scan at a time (starting a thread per scan costs ~1 ms here). The owner
// decides when a result takes effect: in lockstep at the scan's stamp plus a
// fixed simulated latency, waiting for the job if it is not done yet, so
// thread scheduling never changes a run.

#include <algorithm>
#include <condition_variable>
#include <ctime>
#include <vector>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "app/clock.hpp"
#include "autonomy/exploration_pipeline.hpp"

namespace mcq::flight {

class ExplorationWorker {
 public:
  explicit ExplorationWorker(autonomy::ExplorationPipeline& pipeline) : pipeline_(pipeline) {
    thread_ = std::thread([this] { loop(); });
  }
  ~ExplorationWorker() {
    {
      std::lock_guard<std::mutex> lock(m_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  bool busy() const {
    std::lock_guard<std::mutex> lock(m_);
    return job_.has_value() || result_.has_value();
  }
  // Starts a job; the worker must not be busy.
  void submit(autonomy::ExplorationInput&& in) {
    {
      std::lock_guard<std::mutex> lock(m_);
      stamp_ = in.t_s;  // here, not when the thread picks it up: the due time must not race
      job_ = std::move(in);
    }
    cv_.notify_all();
  }
  double jobStamp() const {
    std::lock_guard<std::mutex> lock(m_);
    return stamp_;
  }
  // Non-blocking: the result if the job is done.
  std::optional<autonomy::ExplorationOutput> poll() {
    std::lock_guard<std::mutex> lock(m_);
    return takeLocked();
  }
  // Blocks until the job is done (nullopt when there was none).
  std::optional<autonomy::ExplorationOutput> wait() {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [this] { return !job_.has_value() || result_.has_value(); });
    return takeLocked();
  }
  // Wall time of each exploration step so far (ms), for the mission summary.
  std::vector<double> durations_ms() const {
    std::lock_guard<std::mutex> lock(m_);
    return durations_ms_;
  }
  // The worker thread's CPU time of each step (ms): under load, wall minus CPU
  // is the time the step waited for a core.
  std::vector<double> cpu_ms() const {
    std::lock_guard<std::mutex> lock(m_);
    return cpu_ms_;
  }
  // CPU time of the calling thread, s.
  static double threadCpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }

  // Each step's parts, in the pipeline stopwatch's time (the flight node gives
  // it this thread's CPU clock).
  std::vector<autonomy::StepTiming> timings() const {
    std::lock_guard<std::mutex> lock(m_);
    return timings_;
  }
  // Runs fn on the pipeline while no job is running (e.g. writing the map).
  template <typename Fn>
  auto withIdlePipeline(Fn&& fn) {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [this] { return !running_; });
    return fn(static_cast<const autonomy::ExplorationPipeline&>(pipeline_));
  }

 private:
  std::optional<autonomy::ExplorationOutput> takeLocked() {
    if (!result_) return std::nullopt;
    auto r = std::move(result_);
    result_.reset();
    job_.reset();
    return r;
  }
  void loop() {
    std::unique_lock<std::mutex> lock(m_);
    while (true) {
      cv_.wait(lock, [this] { return quit_ || (job_.has_value() && !result_.has_value() && !running_); });
      if (quit_) return;
      running_ = true;
      autonomy::ExplorationInput in = std::move(*job_);
      lock.unlock();
      // Wall time of the step, for the performance record only (never a decision).
      const double t0 = Clock::wall_s();
      const double c0 = threadCpu_s();
      autonomy::ExplorationOutput out = pipeline_.run(in);
      const double ms = 1e3 * (Clock::wall_s() - t0);
      const double cpu = 1e3 * (threadCpu_s() - c0);
      lock.lock();
      durations_ms_.push_back(ms);
      cpu_ms_.push_back(cpu);
      timings_.push_back(out.timing);
      running_ = false;
      result_ = std::move(out);
      cv_.notify_all();
    }
  }

  autonomy::ExplorationPipeline& pipeline_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::optional<autonomy::ExplorationInput> job_;
  std::optional<autonomy::ExplorationOutput> result_;
  double stamp_ = 0.0;
  std::vector<double> durations_ms_;
  std::vector<double> cpu_ms_;
  std::vector<autonomy::StepTiming> timings_;
  bool running_ = false;
  bool quit_ = false;
  std::thread thread_;
};

}  // namespace mcq::flight
