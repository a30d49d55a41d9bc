#include "autonomy/mission_executive.hpp"

#include <algorithm>
#include <cmath>

#include "autonomy/direction_of_travel.hpp"
#include "autonomy/trajectory.hpp"
#include "mission/energy.hpp"

namespace mcq::autonomy {

using mission::Phase;

namespace {
double yawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}
bool following(Phase p) { return p == Phase::Explore || p == Phase::Reposition || p == Phase::Homing; }
bool holds(Phase p) { return p == Phase::Paused || p == Phase::Failsafe; }
bool descends(Phase p) { return p == Phase::Landing || p == Phase::Aborted; }
}  // namespace

MissionExecutive::MissionExecutive(const FlightStackConfig& config)
    : config_(config), supervisor_(config.supervisor), follower_(config.follower), return_energy_(config.energy) {}

mission::PlanDecision MissionExecutive::offerPlan(const mission::MissionPlan& plan, double t_s) {
  auto d = supervisor_.offerPlan(plan, t_s);
  if (d.accepted) {
    gate_ = ExecutionGate({plan.exploration.stop_and_plan, plan.exploration.stop_planning_s,
                           plan.exploration.stop_segment_m});
    return_energy_.setPlanSpeed(plan.max_speed_m_s);  // the way home is flown under this limit
  }
  return d;
}

bool MissionExecutive::flyingTrajectory() const {
  return supervisor_.hasPlan() && !supervisor_.plan().trajectory.empty();
}

void MissionExecutive::fillExplorationRequest(ExplorationInput& in) {
  const Phase ph = supervisor_.phase();
  // A trajectory plan maps (the map is still made and logged) but does not explore.
  in.explore = (ph == Phase::Explore || ph == Phase::Reposition) && !flyingTrajectory();
  in.plan_home = ph == Phase::Homing;
  // Fly home at take-off height; the landing happens below it.
  in.home_W = supervisor_.home_W() + Eigen::Vector3d(0, 0, supervisor_.hasPlan() ? supervisor_.plan().takeoff_height_m : 0.0);
  if (supervisor_.hasPlan()) {
    in.params = supervisor_.plan().exploration;
    in.geofence = supervisor_.plan().geofence;
  }
  in.p_W = last_est_.p_W;
  // Direction of travel (paper Eq. 2): the estimated velocity, horizontal; the
  // heading at (near) hover or in a vertical climb (direction_of_travel.hpp says why).
  v_fwd_W_ = directionOfTravel(last_est_.v_W, yawOf(last_est_.q_WB), config_.explore_speed_floor_m_s);
  in.v_fwd_W = v_fwd_W_;
}

void MissionExecutive::applyExploration(const ExplorationOutput& out) {
  // Stop-and-plan baseline: a result is not taken while a goal is flown, nor
  // before the vehicle has stopped for the planning time (execution_gate.hpp).
  const bool homing = out.kind == GoalKind::Home || supervisor_.phase() == Phase::Homing;
  if (!gate_.admit(homing, out.t_s)) return;
  const bool was_reposition = has_exploration_ && last_exploration_.kind == GoalKind::Reposition;
  last_exploration_ = out;
  has_exploration_ = true;
  // Landing (at home or in place): no plan steers the vehicle any more; a
  // "no goal" result arriving now must not move the hold to where the
  // vehicle happens to be (the demo's landing went 0.7 m off home that way).
  if (descends(supervisor_.phase())) return;
  if (out.kind == GoalKind::None) {
    if (!holding_) {
      hold_W_ = last_est_.p_W;
      holding_ = true;
    }
    follower_.clear();
    following_ = GoalKind::None;
    return;
  }
  if (!out.path_W.empty()) {
    const bool truncate = gate_.config().stop_and_plan && !homing;
    follower_.setPath(truncate ? firstSegment(out.path_W, gate_.config().segment_m) : out.path_W, last_est_.p_W);
    holding_ = false;
    following_ = out.kind;
  }
  // A re-position is an episode: counted when the vehicle switches to one
  // whose goal is not the one it was already re-positioning to.
  if (out.kind == GoalKind::Reposition && !was_reposition &&
      (!has_reposition_goal_ || (out.goal_W - last_reposition_goal_W_).norm() > config_.reposition_same_goal_m)) {
    ++repositions_;
    last_reposition_goal_W_ = out.goal_W;
    has_reposition_goal_ = true;
  }
}

bool MissionExecutive::detectLanded(const VehicleEstimate& est) {
  const bool vertical_only = est.dead_reckoned || est.attitude_predicted;
  const bool still = vertical_only ? std::abs(est.v_W.z()) < config_.landed_vertical_speed_dead_reckoned_m_s
                                   : est.v_W.norm() < config_.landed_speed_m_s;
  if (still) {
    if (slow_since_t_s_ < 0) slow_since_t_s_ = est.t_s;
    return est.t_s - slow_since_t_s_ >= config_.landed_confirm_s;
  }
  slow_since_t_s_ = -1.0;
  return false;
}

void MissionExecutive::updateReturnEnergy(const VehicleEstimate& est) {
  const Phase ph = supervisor_.phase();
  if (mission::isAirborne(ph)) {
    // What the way home will cost per metre: low-passed power, and the speed
    // while a path is followed (as it will be home); not during a trajectory
    // plan's manoeuvre, nor in the last metres of a path: the way home is one
    // long path, while exploring ends many, and a goal the vehicle hovers
    // next to (demo: 19 s at a re-position goal it could not get
    // closer to) pulled the speed down to 0.56 m/s against the 0.79 m/s it
    // then flew home at, pricing the way home 1.4x too slow.
    const bool on_path = following(ph) && follower_.hasPath() && !holding_ && !flyingTrajectory() &&
                         follower_.remainingLength_m(est.p_W, config_.energy_speed_min_remaining_m) >=
                             config_.energy_speed_min_remaining_m;
    return_energy_.update(est.t_s, battery_.power_W, est.v_W.norm(), on_path);
  }
}

ExecutiveState MissionExecutive::state() const {
  ExecutiveState s;
  s.supervisor = supervisor_.state();
  s.return_energy = return_energy_.state();
  s.battery = battery_;
  s.start_W = start_W_;
  s.start_yaw = start_yaw_;
  s.started = started_;
  s.airborne_seen = airborne_seen_;
  s.hold_W = hold_W_;
  s.holding = holding_;
  s.yaw_hold = yaw_hold_;
  s.landed = landed_;
  s.landing_align = landing_align_;
  s.landing_align_since_t_s = landing_align_since_t_s_;
  s.repositions = repositions_;
  s.following = following_;
  s.has_reposition_goal = has_reposition_goal_;
  s.last_reposition_goal_W = last_reposition_goal_W_;
  s.last_energy_to_home_J = last_energy_to_home_J_;
  s.trajectory_tau_s = trajectory_tau_s_;
  s.trajectory_yaw_rad = trajectory_yaw_rad_;
  s.has_exploration = has_exploration_;
  if (has_exploration_) {
    const auto& e = last_exploration_;
    s.exploration_kind = e.kind;
    s.exploration_goal_W = e.goal_W;
    s.no_reachable_frontier = e.no_reachable_frontier;
    s.frontiers_direct = e.frontiers_direct;
    s.frontiers_indirect = e.frontiers_indirect;
    s.explored_volume_m3 = e.explored_volume_m3;
    s.home_path_length_m = e.home_path_length_m;
  }
  return s;
}

void MissionExecutive::restore(const ExecutiveState& s) {
  supervisor_.restore(s.supervisor);
  if (supervisor_.hasPlan()) {
    const auto& plan = supervisor_.plan();
    gate_ = ExecutionGate({plan.exploration.stop_and_plan, plan.exploration.stop_planning_s,
                           plan.exploration.stop_segment_m});
  }
  return_energy_.restore(s.return_energy);
  battery_ = s.battery;
  start_W_ = s.start_W;
  start_yaw_ = s.start_yaw;
  started_ = s.started;
  airborne_seen_ = s.airborne_seen;
  hold_W_ = s.hold_W;
  yaw_hold_ = s.yaw_hold;
  landed_ = s.landed;
  landing_align_ = s.landing_align;
  landing_align_since_t_s_ = s.landing_align_since_t_s;
  repositions_ = s.repositions;
  following_ = s.following;
  has_reposition_goal_ = s.has_reposition_goal;
  last_reposition_goal_W_ = s.last_reposition_goal_W;
  last_energy_to_home_J_ = s.last_energy_to_home_J;
  trajectory_tau_s_ = s.trajectory_tau_s;
  trajectory_yaw_rad_ = s.trajectory_yaw_rad;
  has_exploration_ = s.has_exploration;
  last_exploration_ = ExplorationOutput{};
  if (has_exploration_) {
    auto& e = last_exploration_;
    e.kind = s.exploration_kind;
    e.goal_W = s.exploration_goal_W;
    e.no_reachable_frontier = s.no_reachable_frontier;
    e.frontiers_direct = static_cast<std::size_t>(s.frontiers_direct);
    e.frontiers_indirect = static_cast<std::size_t>(s.frontiers_indirect);
    e.explored_volume_m3 = s.explored_volume_m3;
    e.home_path_length_m = s.home_path_length_m;
  }
  follower_.clear();
  // No path: hold (where the next state is, unless the phase holds a point of its own).
  holding_ = true;
  const Phase ph = supervisor_.phase();
  resume_hold_ = !holds(ph) && !descends(ph);
  prev_phase_ = ph;  // no phase change to handle: the phase goes on
  has_estimate_ = false;
  slow_since_t_s_ = -1.0;
  last_scan_t_s_ = -1.0;
}

MissionExecutive::Decision MissionExecutive::update(const VehicleEstimate& est, double dt_s) {
  last_est_ = est;
  has_estimate_ = true;
  if (resume_hold_) {
    // The first state after a restore: hold here, heading as the vehicle
    // points, until the next exploration result plans from here.
    hold_W_ = est.p_W;
    yaw_hold_ = yawOf(est.q_WB);
    resume_hold_ = false;
  }
  updateReturnEnergy(est);
  Decision d;
  const Phase before = supervisor_.phase();
  if (before == Phase::Explore || before == Phase::Reposition) {
    const bool exploring_goal = following_ == GoalKind::Direct || following_ == GoalKind::Reposition;
    const bool en_route = exploring_goal && follower_.hasPath() && !holding_ && !follower_.arrived(est.p_W);
    gate_.onStep(est.t_s, en_route, est.v_W.norm());
    // Stop-and-plan: at the end of its path the vehicle stops where it is
    // and hovers until the next plan is taken.
    if (gate_.holdsPosition() && exploring_goal && !holding_) {
      hold_W_ = est.p_W;
      holding_ = true;
    }
  }
  mission::SupervisorInput in;
  in.t_s = est.t_s;
  in.p_W = est.p_W;
  const double h = supervisor_.hasPlan() ? supervisor_.plan().takeoff_height_m : 0.0;
  in.takeoff_height_reached = started_ && est.p_W.z() >= start_W_.z() + h - config_.takeoff_tolerance_m;
  in.landed = landed_;
  in.no_reachable_frontier = has_exploration_ && last_exploration_.no_reachable_frontier;
  in.reposition_active = following_ == GoalKind::Reposition;
  in.trajectory_complete = flyingTrajectory() && trajectory_tau_s_ >= 0.0 &&
                           trajectory_tau_s_ >= supervisor_.plan().trajectory.back().t_s;
  // What the power system says is left: state of charge times capacity, so a
  // pack that did not start full, or lost a string in flight, is seen as it
  // is (capacity - energy used would assume a full, intact pack). Without a
  // reported capacity: the configured one less the energy used.
  in.energy_remaining_J = battery_.capacity_J > 0
                              ? battery_.soc * battery_.capacity_J
                              : config_.supervisor.battery_capacity_J - battery_.energy_used_J;
  in.energy_capacity_J = battery_.capacity_J;
  const double home_len = has_exploration_ && last_exploration_.home_path_length_m >= 0
                              ? last_exploration_.home_path_length_m
                              : 1.5 * (est.p_W - supervisor_.home_W()).norm();
  // Priced at the low-passed power (an instantaneous sample at a climb or yaw
  // manoeuvre, 340 W against 205 W on average in the demo, made it 2.1x too
  // high); the present sample only until the average exists.
  const double cruise_power_W = return_energy_.power_W() > 0 ? return_energy_.power_W() : battery_.power_W;
  in.energy_to_home_J = mission::energyToHome_J(home_len, cruise_power_W, return_energy_.model());
  in.power_W = battery_.power_W;
  in.estimate_ok = !est.dead_reckoned && !est.attitude_predicted;
  in.scans_ok = !mission::isAirborne(before) || scansFresh(est.t_s);
  supervisor_.update(in);
  last_energy_to_home_J_ = in.energy_to_home_J;

  const Phase ph = supervisor_.phase();
  if (ph != prev_phase_) {
    hold_W_ = est.p_W;
    yaw_hold_ = yawOf(est.q_WB);
    slow_since_t_s_ = -1.0;
    if (ph == Phase::TakeOff) {
      start_W_ = est.p_W;
      start_yaw_ = yaw_hold_;
      started_ = true;
      landed_ = false;
      d.took_off = true;  // the controller, its record and the APF start afresh
      trajectory_tau_s_ = -1.0;
    }
    if (ph == Phase::Homing) follower_.clear();  // the next plan is the way home
    landing_align_ = supervisor_.landingAtHome();
    if (landing_align_) {
      hold_W_.head<2>() = supervisor_.home_W().head<2>();
      landing_align_since_t_s_ = est.t_s;
    }
    prev_phase_ = ph;
  }
  // Trajectory time runs while the trajectory is flown (a pause or failsafe
  // hold stops it), from 0 when take-off height is first reached.
  if (ph == Phase::Explore && flyingTrajectory()) {
    if (trajectory_tau_s_ < 0.0) {
      trajectory_tau_s_ = 0.0;
      // Points without a heading keep the one held when the trajectory began.
      trajectory_yaw_rad_ = resolveTrajectoryYaw(supervisor_.plan().trajectory, yaw_hold_);
    } else {
      trajectory_tau_s_ += dt_s;
    }
  }
  if (mission::isAirborne(ph)) airborne_seen_ = true;

  if (landing_align_)
    slow_since_t_s_ = -1.0;  // hovering still over home is not standing on the floor
  else if (descends(ph) && !landed_ && detectLanded(est))
    landed_ = true;
  d.rotors_off = ph == Phase::Idle || ph == Phase::Landed || (descends(ph) && landed_);
  return d;
}

ReferenceRequest MissionExecutive::request(const VehicleEstimate& est) {
  const Phase ph = supervisor_.phase();
  const double yaw = yawOf(est.q_WB);
  ReferenceRequest rq;
  rq.yaw_rad = yaw_hold_;
  if (ph == Phase::Explore && flyingTrajectory() && trajectory_tau_s_ >= 0.0) {
    // A control test manoeuvre is flown as given, without the APF (which would
    // turn it into a 1 m carrot): the plan is for known free space, inside the
    // geofence; the heading is the plan's, else held (yaw costs energy on a
    // coaxial vehicle).
    const Eigen::Vector3d origin = start_W_ + Eigen::Vector3d(0, 0, supervisor_.plan().takeoff_height_m);
    const TrajectorySample r =
        sampleTrajectory(supervisor_.plan().trajectory, origin, trajectory_tau_s_, &trajectory_yaw_rad_);
    rq.avoid = false;
    rq.p_W = r.p_W;
    rq.v_W = r.v_W;
    rq.yaw_rad = r.yaw_rad;
    return rq;
  }
  if (ph == Phase::TakeOff) {
    rq.avoid = false;
    rq.yaw_rad = start_yaw_;
    rq.p_W = start_W_ + Eigen::Vector3d(0, 0, supervisor_.plan().takeoff_height_m);
    return rq;
  }
  if (descends(ph)) {
    rq.avoid = false;
    if (landing_align_) {
      const bool over_home = (est.p_W - hold_W_).head<2>().norm() <= config_.landing_align_m;
      const bool timed_out = est.t_s - landing_align_since_t_s_ >= config_.landing_align_timeout_s;
      if (!over_home && !timed_out) {
        rq.p_W = hold_W_;  // at the height homing ended, over home
        return rq;
      }
      if (!over_home) hold_W_.head<2>() = est.p_W.head<2>();
      landing_align_ = false;
    }
    rq.p_W = Eigen::Vector3d(hold_W_.x(), hold_W_.y(), est.p_W.z() - config_.landing_descent_m);
    return rq;
  }
  Eigen::Vector3d target = hold_W_;
  const bool on_path = following(ph) && follower_.hasPath() && !holding_;
  if (on_path) {
    target = follower_.carrot(est.p_W);
    const Eigen::Vector3d dir = follower_.direction();
    // Heading along the path when it is clearly horizontal; otherwise keep
    // the yaw: on a coaxial vehicle every yaw manoeuvre costs energy.
    if (dir.head<2>().norm() > 0.5) yaw_hold_ = std::atan2(dir.y(), dir.x());
    rq.yaw_rad = yaw_hold_;
  } else if (holds(ph) || following(ph)) {
    rq.yaw_rad = yaw_hold_;
  } else {
    rq.yaw_rad = yaw;
  }
  rq.p_W = target;
  rq.on_path = on_path;
  rq.hold_W = hold_W_;
  rq.scans_fresh = scansFresh(est.t_s);
  return rq;
}

bool MissionExecutive::missionEnded() const {
  const Phase ph = supervisor_.phase();
  return started_ && airborne_seen_ && landed_ && (ph == Phase::Landed || ph == Phase::Aborted);
}

void MissionExecutive::fill(FlightStatus& s) const {
  s.t_s = last_est_.t_s;
  s.phase = supervisor_.phase();
  s.mission_time_s = supervisor_.missionTime_s();
  if (supervisor_.hasPlan()) {
    s.time_budget_s = supervisor_.plan().time_budget_s;
    s.plan_id = supervisor_.plan().plan_id;
    s.plan_version = supervisor_.plan().version;
  }
  s.estimate = last_est_;
  s.yaw_rad = yawOf(last_est_.q_WB);
  const Eigen::Vector3d heading(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0.0);
  s.forward_speed_m_s = last_est_.v_W.dot(heading);
  s.yaw_rate_rad_s = (last_est_.q_WB * last_est_.w_B).z();
  s.battery = battery_;
  s.energy_to_home_J = last_energy_to_home_J_;
  s.explored_volume_m3 = has_exploration_ ? last_exploration_.explored_volume_m3 : 0.0;
  s.distance_from_base_m = (last_est_.p_W - supervisor_.home_W()).norm();
  s.goal_valid = has_exploration_ && last_exploration_.kind != GoalKind::None;
  if (s.goal_valid) {
    s.goal_W = last_exploration_.goal_W;
    s.goal_kind = last_exploration_.kind;
  }
  if (has_exploration_) {
    s.frontiers_direct = last_exploration_.frontiers_direct;
    s.frontiers_indirect = last_exploration_.frontiers_indirect;
  }
  s.repositions = repositions_;
  s.reason = supervisor_.lastReason();
  s.trajectory_time_s = supervisor_.phase() == Phase::Explore ? trajectory_tau_s_ : -1.0;
}

bool MissionExecutive::exploringWithFrontiers() const {
  const Phase ph = supervisor_.phase();
  return (ph == Phase::Explore || ph == Phase::Reposition) && has_exploration_ &&
         (last_exploration_.frontiers_direct + last_exploration_.frontiers_indirect) > 0;
}

}  // namespace mcq::autonomy
