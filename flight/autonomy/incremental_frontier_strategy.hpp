#pragma once
// The paper's goal choice (Sec. "Incremental Frontiers Based Exploration"):
// the explorer's Alg. 2 selection (least alpha in D, else least Eq. 3 cost in
// I: a global re-position), with the pipeline's rules for flying it: a dead
// end is confirmed before a re-position replaces the direct goal, a
// re-position is kept until reached, a refused or stalled goal is set aside
// and the next one tried.
#include "autonomy/goal_strategy.hpp"

namespace mcq::autonomy {

class IncrementalFrontierStrategy final : public GoalStrategy {
 public:
  const char* name() const override { return mission::kStrategyIncremental; }
  void explore(GoalServices& s, const ExplorationInput& in, explorer::ExplorationResult& r,
               ExplorationOutput& out) override;
};

// True if a frontier cluster of the explorer's last classification has its
// view point within radius_m of p_W (the goal flown is still a frontier).
bool clusterNear(const explorer::Explorer& e, const Eigen::Vector3d& p_W, double radius_m);

// The baselines' ceiling: the top of the known map less the clearance. The
// open top of a skylight shaft is the one place a goal can get there (the
// sky returns no lidar hit, so it stays unknown and its frontiers never
// close; both baselines climbed the default tube's shaft and touched its
// rim at z = 15 m); no goal above this, so the vehicle's sphere stays under
// every surface the map knows. Walks the tree's leaves: call it when choosing.
double goalCeiling_m(const mapping::Mapper& mapper, double clearance_m);

// A geofence shrunk by margin_m on every side contains p_W.
bool insideShrunk(const mission::Geofence& g, const Eigen::Vector3d& p_W, double margin_m);

}  // namespace mcq::autonomy
