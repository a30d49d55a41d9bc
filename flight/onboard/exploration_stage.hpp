#pragma once
// The exploration pipeline (mapping, frontiers, D*+) as a job beside the
// control loop, under one determinism rule: a scan stamped t starts a job
// whose result takes effect at t + latency_s of simulated time. In lockstep
// the step at that time waits for the job (the simulator waits for the
// step's answer), so thread scheduling never changes a run and the latency
// the vehicle sees is the one a real computer would give; paced, a result is
// taken when it is ready and counted late if it missed its time.
//
// The map belongs to the job: everything that reads it (map.bt, the map
// snapshots, the ground's map request) runs on the runner after the job in
// flight, never beside it.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/exploration_pipeline.hpp"
#include "onboard/job_runner.hpp"

namespace mcq::onboard {

struct ExplorationStageConfig {
  double latency_s = 0.1;  // a scan's result takes effect this much later (simulated time)
  // Optional stopwatches (s) around each job, for the performance record
  // only, never a decision: the process gives wall time and the worker
  // thread's CPU time.
  std::function<double()> wall_s;
  std::function<double()> cpu_s;
};

class ExplorationStage {
 public:
  ExplorationStage(const autonomy::ExplorationPipelineConfig& pipeline, const ExplorationStageConfig& config,
                   JobRunner& runner);
  // Waits for the job in flight: it works on this object's pipeline and buffers.
  ~ExplorationStage() { runner_.wait(); }
  ExplorationStage(const ExplorationStage&) = delete;
  ExplorationStage& operator=(const ExplorationStage&) = delete;

  // A job is in flight or its result not taken yet: no new scan is started.
  bool busy() const { return busy_; }
  // Starts the job for `in`; first the map as it was before this scan is
  // written to each of `snapshots_before` (temp file + rename).
  void submit(autonomy::ExplorationInput&& in, std::vector<std::string> snapshots_before = {});
  // The result due at step time t_s, if any (see above).
  std::optional<autonomy::ExplorationOutput> due(double t_s, bool lockstep);
  // Waits for the job in flight and drops its result (end of the run).
  void drain();
  // Writes the map after the job in flight (its result stays pending).
  bool writeMap(const std::string& path_bt);
  // The same, atomically (temp file + rename) to each path.
  void writeSnapshots(const std::vector<std::string>& paths);
  // A restarted flight: the map of its checkpoint, before any scan
  // (autonomy::ExplorationPipeline::restoreMap). Throws std::runtime_error.
  std::size_t restoreMap(const std::string& path_bt, const std::optional<mission::ExplorationParams>& params);

  double resolution_m() const { return resolution_m_; }
  std::uint64_t lateResults() const { return late_results_; }
  // Per job, in the stopwatches' time and the pipeline's own (ms); read
  // while no job runs (after writeMap or drain).
  const std::vector<double>& wallMs() const { return wall_ms_; }
  const std::vector<double>& cpuMs() const { return cpu_ms_; }
  const std::vector<autonomy::StepTiming>& timings() const { return timings_; }

 private:
  void runJob();

  autonomy::ExplorationPipeline pipeline_;  // touched by the job only
  ExplorationStageConfig config_;
  JobRunner& runner_;
  double resolution_m_;
  bool busy_ = false;
  double stamp_s_ = 0.0;  // the job's scan stamp, set at submit: the due time must not race
  autonomy::ExplorationInput in_;
  std::vector<std::string> snapshots_;
  autonomy::ExplorationOutput out_;
  std::uint64_t late_results_ = 0;
  std::vector<double> wall_ms_, cpu_ms_;
  std::vector<autonomy::StepTiming> timings_;
};

// Writes the pipeline's map to path_bt through path_bt + ".tmp" and a
// rename: a reader never sees half a map.
bool writeMapAtomically(const autonomy::ExplorationPipeline& pipeline, const std::string& path_bt);

}  // namespace mcq::onboard
