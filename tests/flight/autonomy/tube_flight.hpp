#pragma once
// The flight stack flying the simulated vehicle in a straight tube, no DDS:
// mcq_sim_engine (dynamics, lidar at 10 Hz, estimator noise) and
// autonomy::FlightStack wired as the flight process wires them (scans turned
// into world points with the estimate, flight/app/convert.hpp scanToWorld;
// the stack's rotor speeds applied to the next physics step). No explorer:
// the test hands the stack its paths itself.
#include <cmath>
#include <functional>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "autonomy/flight_stack.hpp"
#include "engine/simulation.hpp"
#include "world/world.hpp"

namespace mcq::testing {

// A smooth straight tube of this radius, 40 m along +x, axis at z = 0; the
// vehicle starts on its floor at x = 3 m.
inline std::shared_ptr<const world::World> straightTube(double radius_m) {
  const std::string r = std::to_string(radius_m);
  const std::string yaml = "name: tube\nseed: 1\nroughness: 0.0\nboulders: 0\n"
                           "nodes:\n  - {id: a, pos: [0, 0, 0]}\n  - {id: b, pos: [40, 0, 0]}\n"
                           "tubes:\n  - {from: a, to: b, radius: [" + r + ", " + r + "]}\n"
                           "skylight: a\nstart: {pos: [3, 0, 0], yaw: 0}\n";
  return std::make_shared<const world::World>(world::World::fromSpec(world::parseWorldYaml(yaml, "tube")));
}

class TubeFlight {
 public:
  // Takes off from the tube floor to the tube's axis (z = 0).
  TubeFlight(double radius_m, const autonomy::FlightStackConfig& stack_config = {},
             double max_speed_m_s = 0.8)
      : sim_(simConfig(), straightTube(radius_m)), stack_(stack_config) {
    mission::MissionPlan plan;
    plan.plan_id = "tube";
    plan.time_budget_s = 600.0;
    plan.max_speed_m_s = max_speed_m_s;
    plan.takeoff_height_m = -sim_.truth().p_W.z();  // up to the axis
    if (!stack_.offerPlan(plan, 0.0).accepted) throw std::runtime_error("plan refused");
    step();
    if (!stack_.command(mission::CommandKind::Start, sim_.time_s()).accepted)
      throw std::runtime_error("start refused");
  }

  // One 5 ms step: the scan (if one is due) and the estimate to the stack, its
  // command to the simulator. extra_points_W: added to every scan (an obstacle
  // the world does not have).
  void step() {
    const double t = sim_.time_s();
    const sensors::Estimate& e = sim_.estimate();
    autonomy::VehicleEstimate est;
    est.t_s = t;
    est.p_W = e.p_W;
    est.v_W = e.v_W;
    est.q_WB = e.q_WB;
    est.w_B = e.w_B;
    if (sim_.scanDue()) {
      const Eigen::Vector3d p_B_L(0.0, 0.0, 0.15);  // sensors::lidarPose's mount
      const Eigen::Vector3d origin = est.p_W + est.q_WB * p_B_L;
      const Eigen::Matrix3f R = est.q_WB.toRotationMatrix().cast<float>();
      const Eigen::Vector3f o = origin.cast<float>();
      points_W_.clear();
      for (const auto& pt : sim_.scan()) points_W_.push_back(R * Eigen::Vector3f(pt.x, pt.y, pt.z) + o);
      points_W_.insert(points_W_.end(), extra_points_W.begin(), extra_points_W.end());
      stack_.onScan(t, points_W_, origin);
    }
    const auto omega = stack_.step(est);
    sim_.applyCommand(omega);
    sim_.advance();
  }
  // Steps until t_s, calling watch(truth) after each.
  void flyTo(double t_s, const std::function<void(const dynamics::RigidBodyState&)>& watch = {}) {
    while (sim_.time_s() < t_s - 1e-9) {
      step();
      if (watch) watch(sim_.truth());
    }
  }
  // A path for the stack to follow (as an exploration result would bring it).
  void follow(const std::vector<Eigen::Vector3d>& path_W) {
    autonomy::ExplorationOutput out;
    out.t_s = sim_.time_s();
    out.kind = autonomy::GoalKind::Direct;
    out.goal_W = path_W.back();
    out.path_W = path_W;
    out.new_goal = true;
    out.frontiers_direct = 1;
    stack_.applyExploration(out);
  }

  sim::Simulation& sim() { return sim_; }
  autonomy::FlightStack& stack() { return stack_; }
  std::vector<Eigen::Vector3f> extra_points_W;

 private:
  static sim::SimulationConfig simConfig() {
    sim::SimulationConfig sc;
    sc.lidar.threads = 1;  // a loaded 2-core machine; the scan is the same for a seed
    return sc;
  }
  sim::Simulation sim_;
  autonomy::FlightStack stack_;
  std::vector<Eigen::Vector3f> points_W_;
};

// Motion over a window: the spread of the position and the speed.
struct MotionStats {
  Eigen::Vector3d min_W = Eigen::Vector3d::Constant(1e9), max_W = Eigen::Vector3d::Constant(-1e9);
  double max_speed_m_s = 0.0, speed_sq_sum = 0.0;
  long n = 0;
  void add(const dynamics::RigidBodyState& s) {
    min_W = min_W.cwiseMin(s.p_W);
    max_W = max_W.cwiseMax(s.p_W);
    max_speed_m_s = std::max(max_speed_m_s, s.v_W.norm());
    speed_sq_sum += s.v_W.squaredNorm();
    ++n;
  }
  double rmsSpeed() const { return n > 0 ? std::sqrt(speed_sq_sum / static_cast<double>(n)) : 0.0; }
  Eigen::Vector3d peakToPeak() const { return max_W - min_W; }
};

}  // namespace mcq::testing
