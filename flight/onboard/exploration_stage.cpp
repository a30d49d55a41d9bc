#include "onboard/exploration_stage.hpp"

#include <exception>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace mcq::onboard {

bool writeMapAtomically(const autonomy::ExplorationPipeline& pipeline, const std::string& path_bt) {
  const std::string tmp = path_bt + ".tmp";
  if (!pipeline.writeMap(tmp)) return false;
  std::error_code ec;
  std::filesystem::rename(tmp, path_bt, ec);
  return !ec;
}

ExplorationStage::ExplorationStage(const autonomy::ExplorationPipelineConfig& pipeline,
                                   const ExplorationStageConfig& config, JobRunner& runner)
    : pipeline_(pipeline), config_(config), runner_(runner), resolution_m_(pipeline.mapper.resolution_m) {}

void ExplorationStage::submit(autonomy::ExplorationInput&& in, std::vector<std::string> snapshots_before) {
  stamp_s_ = in.t_s;
  in_ = std::move(in);
  snapshots_ = std::move(snapshots_before);
  busy_ = true;
  runner_.start([this] { runJob(); });
}

void ExplorationStage::runJob() {
  for (const auto& path : snapshots_) writeMapAtomically(pipeline_, path);
  const double w0 = config_.wall_s ? config_.wall_s() : 0.0;
  const double c0 = config_.cpu_s ? config_.cpu_s() : 0.0;
  // A job that throws must not take the process with it: the result says
  // what failed and the flight reacts safely (Onboard::applyResult).
  try {
    out_ = pipeline_.run(in_);
  } catch (const std::exception& e) {
    out_ = autonomy::ExplorationOutput{};
    out_.t_s = in_.t_s;
    out_.no_reachable_frontier = true;
    out_.error = e.what();
    out_.note = std::string("exploration step failed: ") + e.what();
  }
  if (config_.wall_s) wall_ms_.push_back(1e3 * (config_.wall_s() - w0));
  if (config_.cpu_s) cpu_ms_.push_back(1e3 * (config_.cpu_s() - c0));
  timings_.push_back(out_.timing);
}

std::optional<autonomy::ExplorationOutput> ExplorationStage::due(double t_s, bool lockstep) {
  if (!busy_) return std::nullopt;
  if (lockstep) {
    if (t_s + 1e-9 < stamp_s_ + config_.latency_s) return std::nullopt;
    runner_.wait();
  } else {
    if (!runner_.done()) return std::nullopt;
    if (t_s > out_.t_s + config_.latency_s) ++late_results_;
  }
  busy_ = false;
  return std::move(out_);
}

void ExplorationStage::drain() {
  runner_.wait();
  busy_ = false;
}

bool ExplorationStage::writeMap(const std::string& path_bt) {
  runner_.wait();
  bool ok = false;
  runner_.start([this, &ok, &path_bt] { ok = pipeline_.writeMap(path_bt); });
  runner_.wait();
  return ok;
}

void ExplorationStage::writeSnapshots(const std::vector<std::string>& paths) {
  if (paths.empty()) return;
  runner_.wait();
  runner_.start([this, &paths] {
    for (const auto& p : paths) writeMapAtomically(pipeline_, p);
  });
  runner_.wait();
}

std::size_t ExplorationStage::restoreMap(const std::string& path_bt,
                                        const std::optional<mission::ExplorationParams>& params) {
  runner_.wait();
  std::size_t cells = 0;
  std::string error;
  runner_.start([&] {
    try {
      cells = pipeline_.restoreMap(path_bt, params);
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  runner_.wait();
  if (!error.empty()) throw std::runtime_error(error);
  return cells;
}

}  // namespace mcq::onboard
