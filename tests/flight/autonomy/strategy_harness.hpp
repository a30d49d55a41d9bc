#pragma once
// A hand-built map and the pipeline's services around it, to run one goal
// strategy on it without scans (GoalServices: the mapper, the explorer, a
// D*+ planner on a cost layer of its own).
#include <memory>
#include <set>
#include <tuple>
#include <vector>

#include "autonomy/exploration_pipeline.hpp"
#include "map_builder.hpp"  // tests/flight/explorer
#include "planner/dstar_plus.hpp"

namespace mcq::autonomy::testing {

using explorer::testing::CellBox;
using explorer::testing::cellKey;

// Free boxes; every other cell of the free boxes' bounding box grown by one
// cell is occupied, except those of the unknown boxes (openings).
inline void buildWorld(mapping::Mapper& m, const std::vector<CellBox>& free_boxes,
                       const std::vector<CellBox>& unknown_boxes) {
  CellBox all = free_boxes.front();
  for (const auto& b : free_boxes) {
    all.x0 = std::min(all.x0, b.x0), all.x1 = std::max(all.x1, b.x1);
    all.y0 = std::min(all.y0, b.y0), all.y1 = std::max(all.y1, b.y1);
    all.z0 = std::min(all.z0, b.z0), all.z1 = std::max(all.z1, b.z1);
  }
  const auto in = [](const CellBox& b, int x, int y, int z) {
    return x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1 && z >= b.z0 && z <= b.z1;
  };
  std::vector<octomap::OcTreeKey> free, occ;
  for (int x = all.x0 - 1; x <= all.x1 + 1; ++x)
    for (int y = all.y0 - 1; y <= all.y1 + 1; ++y)
      for (int z = all.z0 - 1; z <= all.z1 + 1; ++z) {
        bool f = false, u = false;
        for (const auto& b : free_boxes) f = f || in(b, x, y, z);
        for (const auto& b : unknown_boxes) u = u || in(b, x, y, z);
        if (f) free.push_back(cellKey(x, y, z));
        else if (!u) occ.push_back(cellKey(x, y, z));
      }
  m.insertCells(free, occ);
}

inline ExplorationPipelineConfig smallMapConfig() {
  ExplorationPipelineConfig c;
  c.planner.cost.vehicle_radius_m = 0.6;  // the test corridors are 4 m wide
  c.planner.snap_radius_m = 2.0;
  c.explorer.view_point_clearance_m = c.planner.cost.vehicle_radius_m;
  c.explorer.detector.known_radius_m = 1.0;
  return c;
}

class Harness final : public GoalServices {
 public:
  explicit Harness(const ExplorationPipelineConfig& c)
      : config_(c),
        explorer_(c.explorer),
        layer_(std::make_shared<planner::CostMap>(c.planner.cost)),
        planner_(c.planner, layer_) {
    goal_.progress = GoalProgress(c.goal_progress);
  }
  mapping::Mapper& map() { return mapper_; }

  // The explorer's update of this scan (Alg. 1 on the map's changes, Alg. 2).
  explorer::ExplorationResult update(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_fwd_W) {
    explorer::ExplorationResult r;
    explorer_.updateFrontiers(mapper_, p_W, r);
    explorer_.classifyAndSelect(mapper_, p_W, v_fwd_W, r);
    mapper_.resetChangeDetection();
    return r;
  }
  // One step of the strategy at p_W.
  ExplorationOutput step(GoalStrategy& s, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_fwd_W, double t_s = 0.0) {
    ExplorationInput in;
    in.t_s = t_s;
    in.p_W = p_W;
    in.v_fwd_W = v_fwd_W;
    explorer::ExplorationResult r = update(p_W, v_fwd_W);
    ExplorationOutput out;
    out.t_s = t_s;
    out.frontiers_direct = r.num_direct;
    out.frontiers_indirect = r.num_indirect;
    s.explore(*this, in, r, out);
    goal_.kind = out.kind;
    last_result_ = r;
    return out;
  }
  const explorer::ExplorationResult& lastResult() const { return last_result_; }
  int searches() const { return searches_; }

  const mapping::Mapper& mapper() const override { return mapper_; }
  explorer::Explorer& explorer() override { return explorer_; }
  const ExplorationPipelineConfig& config() const override { return config_; }
  GoalState& goal() override { return goal_; }
  bool planGoal(const Eigen::Vector3d& p_W, const Eigen::Vector3d& goal_W, bool same_goal,
                planner::Path& path) override {
    ++searches_;
    if (same_goal && planner_.replan(p_W, path)) return true;
    return planner_.plan(mapper_.tree(), p_W, goal_W, path);
  }
  std::string plannerReason() const override { return planner_.lastStats().reason; }
  planner::CostMap& sharedCostLayer() override {
    if (!layer_->built() || layer_->map() != &mapper_.tree()) layer_->build(mapper_.tree());
    return *layer_;
  }

 private:
  ExplorationPipelineConfig config_;
  mapping::Mapper mapper_;
  explorer::Explorer explorer_;
  std::shared_ptr<planner::CostMap> layer_;
  planner::DStarPlus planner_;
  GoalState goal_;
  explorer::ExplorationResult last_result_;
  int searches_ = 0;
};

}  // namespace mcq::autonomy::testing
