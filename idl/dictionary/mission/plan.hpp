#pragma once
// The mission plan: what the ground uploads and the flight stack executes.
// Mirrors mcq::msg::MissionPlan (idl/mcq_mission.idl) field for field.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mcq::mission {

// Parameters of the incremental frontier exploration (paper Sec. "Incremental
// Frontiers Based Exploration", Algorithms 1 and 2, Eq. 3). The paper gives no
// numbers; the defaults are tuned for a 5-15 m wide tube mapped at 0.2 m and
// equal mcq::explorer::ExplorerConfig's except W_h (3 /m here, the value every
// shipped plan flies; the explorer's own default, 1 /m, applies only before a
// plan arrives).
struct ExplorationParams {
  int n_neighbours = 3;           // n: neighbours a frontier needs (1..26); the explorer
                                  // counts unknown ones (occupied ones are excluded anyway)
  double known_radius_m = 2.0;    // r: sphere around the vehicle counted as known, m (r < sensor range)
  double fov_h_rad = 1.5707963267948966;  // theta: horizontal FOV of the direct set D, rad (90 deg)
  double height_band_m = 1.5;     // h_r: max height difference of a direct frontier, m
  double w_angle = 1.0;           // W_alpha of Eq. 3, 1/rad
  double w_height = 3.0;          // W_h of Eq. 3, 1/m: high, so the ceiling and floor the VLP-16 cannot see (+-15 deg) rarely win a re-position
  double w_distance = 0.1;        // W_d of Eq. 3, 1/m
  // Execution (flight/autonomy/execution_gate.hpp): false = plan while flying
  // (the paper); true = the explore-stop-plan baseline, which stops at each
  // goal and waits stop_planning_s before it takes the next plan.
  bool stop_and_plan = false;
  double stop_planning_s = 2.0;   // s, [0, 60]
  double stop_segment_m = 5.0;    // path flown per plan, m, (0, 1000]
  // Where to go (docs/baselines.md): kStrategyIncremental (the paper),
  // kStrategyNearest (Yamauchi's nearest frontier) or kStrategyGraph (after GBPlanner).
  std::string strategy = "incremental_frontier";
};

inline constexpr const char* kStrategyIncremental = "incremental_frontier";
inline constexpr const char* kStrategyNearest = "nearest_frontier";
inline constexpr const char* kStrategyGraph = "graph_based";
// True for the three names above.
bool knownStrategy(const std::string& name);

struct Geofence {
  Eigen::Vector3d min_W{-1000.0, -1000.0, -100.0};  // m
  Eigen::Vector3d max_W{1000.0, 1000.0, 100.0};     // m
  bool enabled = false;

  bool contains(const Eigen::Vector3d& p_W) const {
    return (p_W.array() >= min_W.array()).all() && (p_W.array() <= max_W.array()).all();
  }
};

// A point of a trajectory plan: the reference is linear between points and
// two points at the same time make a step (docs/mission.md). The heading is
// optional per point: a point without one keeps the previous point's (the
// first ones the heading held when the trajectory began); between two
// headings it turns the shorter way round.
struct TrajectoryPoint {
  double t_s = 0.0;                                // since take-off height was reached, s
  Eigen::Vector3d p_H = Eigen::Vector3d::Zero();   // offset from the hover point (home + take-off height), m
  bool has_yaw = false;
  double yaw_rad = 0.0;                            // world heading (x axis = 0, counter-clockwise), rad
};

struct MissionPlan {
  std::string plan_id;             // non-empty; (plan_id, version) identifies a plan
  std::uint32_t version = 1;
  double time_budget_s = 900.0;    // exploration time before homing (paper: 10 and 15 min), s
  double max_speed_m_s = 0.8;      // speed limit (paper flies 0.8 and 1.5), m/s
  double takeoff_height_m = 1.5;   // height above the start point, m
  ExplorationParams exploration;
  double battery_reserve_frac = 0.2;  // energy kept on arrival home, fraction of capacity
  bool home_at_start = true;       // true: home is where the start command found the vehicle
  Eigen::Vector3d home_W = Eigen::Vector3d::Zero();  // used when !home_at_start, m
  Geofence geofence;
  std::string world;               // informative (world file name)
  std::string vehicle;             // informative (vehicle name)
  // Empty: explore. Otherwise a control test manoeuvre flown as a
  // time-parametrised reference instead of exploring, then home and land.
  std::vector<TrajectoryPoint> trajectory;
};

// Field-by-field equality (exact doubles: a re-sent plan is a bit-identical copy).
bool samePlanContent(const MissionPlan& a, const MissionPlan& b);

}  // namespace mcq::mission
