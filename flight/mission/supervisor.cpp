#include "mission/supervisor.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace mcq::mission {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string planName(const MissionPlan& p) {
  return "'" + p.plan_id + "' v" + std::to_string(p.version);
}

}  // namespace

MissionSupervisor::MissionSupervisor(const Config& config) : config_(config) {}

double MissionSupervisor::reserve_J() const {
  const double capacity_J = capacity_J_ > 0.0 ? capacity_J_ : config_.battery_capacity_J;
  return has_plan_ ? plan_.battery_reserve_frac * capacity_J : 0.0;
}

std::vector<Transition> MissionSupervisor::takeTransitions() {
  std::vector<Transition> out;
  out.swap(transitions_);
  return out;
}

SupervisorState MissionSupervisor::state() const {
  SupervisorState s;
  s.plan = plan_;
  s.has_plan = has_plan_;
  s.phase = phase_;
  s.resume_phase = resume_phase_;
  s.failsafe_from = failsafe_from_;
  s.mission_start_t_s = mission_start_t_s_;
  s.mission_time_s = mission_time_s_;
  s.last_transition_t_s = last_transition_t_s_;
  s.last_reason = last_reason_;
  s.home_W = home_W_;
  s.unhealthy_since_t_s = unhealthy_since_t_s_;
  s.no_frontier_since_t_s = no_frontier_since_t_s_;
  s.link_lost_since_t_s = link_lost_since_t_s_;
  s.aborted_down = aborted_down_;
  s.landing_at_home = landing_at_home_;
  s.capacity_J = capacity_J_;
  return s;
}

void MissionSupervisor::restore(const SupervisorState& s) {
  plan_ = s.plan;
  has_plan_ = s.has_plan;
  phase_ = s.phase;
  resume_phase_ = s.resume_phase;
  failsafe_from_ = s.failsafe_from;
  mission_start_t_s_ = s.mission_start_t_s;
  mission_time_s_ = s.mission_time_s;
  last_transition_t_s_ = s.last_transition_t_s;
  last_reason_ = s.last_reason;
  home_W_ = s.home_W;
  unhealthy_since_t_s_ = s.unhealthy_since_t_s;
  no_frontier_since_t_s_ = s.no_frontier_since_t_s;
  link_lost_since_t_s_ = s.link_lost_since_t_s;
  aborted_down_ = s.aborted_down;
  landing_at_home_ = s.landing_at_home;
  capacity_J_ = s.capacity_J;
  has_input_ = false;
  last_in_ = SupervisorInput{};
  transitions_.clear();
}

void MissionSupervisor::transition(Phase to, double t_s, const std::string& reason) {
  transitions_.push_back({t_s, phase_, to, reason});
  landing_at_home_ = false;
  phase_ = to;
  last_reason_ = reason;
  last_transition_t_s_ = t_s;
}

PlanDecision MissionSupervisor::offerPlan(const MissionPlan& plan, double t_s) {
  (void)t_s;  // decisions do not depend on time; kept for symmetry and logs
  PlanDecision d;
  d.issues = validatePlan(plan);
  if (!d.issues.empty()) {
    d.reason = "plan " + planName(plan) + " rejected: " + formatIssues(d.issues);
    return d;
  }
  if (has_plan_ && plan.plan_id == plan_.plan_id && plan.version == plan_.version) {
    if (samePlanContent(plan, plan_)) {
      d.accepted = true;  // a re-send (e.g. transient-local replay): harmless, no reset
      d.reason = "plan " + planName(plan) + " already accepted";
    } else {
      d.reason = "plan " + planName(plan) +
                 " rejected: same id and version as the accepted plan but different content "
                 "(bump the version)";
    }
    return d;
  }
  const bool busy = isAirborne(phase_) && !(phase_ == Phase::Aborted && aborted_down_);
  if (busy) {
    d.reason = "plan " + planName(plan) + " rejected: vehicle is flying (phase " +
               toString(phase_) + ") with plan " + planName(plan_) + "; land first";
    return d;
  }
  plan_ = plan;
  has_plan_ = true;
  d.accepted = true;
  d.reason = "plan " + planName(plan) + " accepted";
  if (phase_ == Phase::Idle) last_reason_ = d.reason;
  return d;
}

CommandDecision MissionSupervisor::reject(CommandKind kind, const std::string& why) const {
  return {false, std::string(toString(kind)) + " rejected: " + why};
}

CommandDecision MissionSupervisor::command(CommandKind kind, double t_s) {
  const std::string in_phase = std::string("phase is ") + toString(phase_);
  const bool down = !isAirborne(phase_) || (phase_ == Phase::Aborted && aborted_down_);
  switch (kind) {
    case CommandKind::Start: {
      if (!has_plan_) return reject(kind, "no plan accepted");
      if (!down) return reject(kind, "mission already running (" + in_phase + ")");
      if (!has_input_) return reject(kind, "no state from the flight stack yet");
      if (!healthy(last_in_)) return reject(kind, "state estimate or scans not healthy");
      home_W_ = plan_.home_at_start ? last_in_.p_W : plan_.home_W;
      mission_start_t_s_ = t_s;
      mission_time_s_ = 0.0;
      unhealthy_since_t_s_ = no_frontier_since_t_s_ = link_lost_since_t_s_ = -1.0;
      aborted_down_ = false;
      transition(Phase::TakeOff, t_s, "start: plan " + planName(plan_));
      return accept("start accepted");
    }
    case CommandKind::Pause:
      if (phase_ == Phase::Paused) return accept("already paused");
      if (phase_ == Phase::TakeOff || phase_ == Phase::Explore || phase_ == Phase::Reposition ||
          phase_ == Phase::Homing) {
        resume_phase_ = phase_;
        transition(Phase::Paused, t_s, "pause command: holding position");
        return accept("pause accepted");
      }
      return reject(kind, down ? "not flying" : "cannot pause while " + std::string(toString(phase_)));
    case CommandKind::Resume:
      if (phase_ != Phase::Paused) return reject(kind, "not paused (" + in_phase + ")");
      transition(resume_phase_, t_s, "resume command");
      return accept("resume accepted");
    case CommandKind::Home:
      if (phase_ == Phase::Homing) return accept("already homing");
      if (phase_ == Phase::TakeOff || phase_ == Phase::Explore || phase_ == Phase::Reposition ||
          phase_ == Phase::Paused) {
        transition(Phase::Homing, t_s, "home command");
        return accept("home accepted");
      }
      if (phase_ == Phase::Failsafe) return reject(kind, "failsafe: navigation not healthy");
      return reject(kind, down ? "not flying" : "cannot go home while " + std::string(toString(phase_)));
    case CommandKind::Land:
      if (phase_ == Phase::Landing) return accept("already landing");
      if (down) return reject(kind, "not flying");
      if (phase_ == Phase::Aborted) return reject(kind, "aborted: already landing in place");
      transition(Phase::Landing, t_s, "land command: landing in place");
      return accept("land accepted");
    case CommandKind::Abort:
      if (phase_ == Phase::Aborted) return accept("already aborted");
      if (down) return reject(kind, "not flying");
      transition(Phase::Aborted, t_s, "abort command: landing in place");
      return accept("abort accepted");
  }
  return reject(kind, "unknown command");
}

bool MissionSupervisor::checkReturnTriggers(const SupervisorInput& in, bool exploring) {
  // Energy-aware return: go home while the energy still covers the way home
  // plus the reserve, looking ahead by the present power draw so the limit is
  // not crossed between two steps.
  const double reserve = reserve_J();
  const double after_lookahead_J = in.energy_remaining_J - in.power_W * config_.energy_lookahead_s;
  if (after_lookahead_J < in.energy_to_home_J + reserve) {
    transition(Phase::Homing, in.t_s,
               "energy: " + fmt("%.0f", in.energy_remaining_J) + " J left, home needs " +
                   fmt("%.0f", in.energy_to_home_J) + " J + reserve " + fmt("%.0f", reserve) +
                   " J");
    return true;
  }
  // Paper Sec. 7 "Lava Tube Simulated Exploration Mission": homing is triggered as
  // soon as the mission time exceeds the budget.
  if (mission_time_s_ >= plan_.time_budget_s) {
    transition(Phase::Homing, in.t_s, "time budget of " + fmt("%.0f", plan_.time_budget_s) + " s reached");
    return true;
  }
  if (plan_.geofence.enabled && !plan_.geofence.contains(in.p_W)) {
    transition(Phase::Homing, in.t_s, "geofence breached");
    return true;
  }
  if (config_.link_loss_home_after_s > 0.0 && link_lost_since_t_s_ >= 0.0 &&
      in.t_s - link_lost_since_t_s_ >= config_.link_loss_home_after_s) {
    transition(Phase::Homing, in.t_s, "ground link lost for " + fmt("%.1f", in.t_s - link_lost_since_t_s_) + " s");
    return true;
  }
  if (exploring && no_frontier_since_t_s_ >= 0.0 &&
      in.t_s - no_frontier_since_t_s_ >= config_.no_frontier_confirm_s) {
    transition(Phase::Homing, in.t_s, "exploration complete: no reachable frontier");
    return true;
  }
  return false;
}

void MissionSupervisor::update(const SupervisorInput& in) {
  has_input_ = true;
  last_in_ = in;
  if (in.energy_capacity_J > 0.0 && std::isfinite(in.energy_capacity_J)) capacity_J_ = in.energy_capacity_J;
  const bool ok = healthy(in);
  if (ok) unhealthy_since_t_s_ = -1.0;
  else if (unhealthy_since_t_s_ < 0.0) unhealthy_since_t_s_ = in.t_s;
  if (!in.no_reachable_frontier) no_frontier_since_t_s_ = -1.0;
  else if (no_frontier_since_t_s_ < 0.0) no_frontier_since_t_s_ = in.t_s;
  if (in.link_ok) link_lost_since_t_s_ = -1.0;
  else if (link_lost_since_t_s_ < 0.0) link_lost_since_t_s_ = in.t_s;

  if (phase_ == Phase::Idle || phase_ == Phase::Landed) return;
  if (phase_ == Phase::Aborted && aborted_down_) return;
  mission_time_s_ = in.t_s - mission_start_t_s_;

  const double unhealthy_for_s = ok ? 0.0 : in.t_s - unhealthy_since_t_s_;
  const char* health_why = !in.estimate_ok ? "state estimate lost" : "lidar scans lost";

  switch (phase_) {
    case Phase::Aborted:
      if (in.landed) {
        aborted_down_ = true;
        last_reason_ = "aborted: landed in place";
        last_transition_t_s_ = in.t_s;
      }
      return;
    case Phase::Landing:
      if (in.landed) transition(Phase::Landed, in.t_s, "landed");
      return;
    case Phase::Failsafe:
      if (ok) {
        transition(failsafe_from_, in.t_s, "failsafe cleared: estimate and scans restored");
      } else if (in.t_s - last_transition_t_s_ >= (in.estimate_ok ? config_.failsafe_land_after_s
                                                                  : config_.failsafe_estimate_land_after_s)) {
        transition(Phase::Landing, in.t_s,
                   std::string("failsafe: ") + health_why + " for " + fmt("%.1f", unhealthy_for_s) +
                       " s, landing in place");
      }
      return;
    default:
      break;
  }

  // Airborne phases that can fall into failsafe.
  if (!ok && unhealthy_for_s >= config_.failsafe_enter_after_s) {
    failsafe_from_ = phase_;
    transition(Phase::Failsafe, in.t_s, std::string("failsafe: ") + health_why + ", holding position");
    return;
  }

  switch (phase_) {
    case Phase::TakeOff:
      if (checkReturnTriggers(in, false)) return;
      if (in.takeoff_height_reached)
        transition(Phase::Explore, in.t_s, "take-off height reached");
      return;
    case Phase::Explore:
      if (checkReturnTriggers(in, true)) return;
      if (in.trajectory_complete) {
        transition(Phase::Homing, in.t_s, "trajectory flown: homing");
        return;
      }
      if (in.reposition_active) transition(Phase::Reposition, in.t_s, "dead end: global re-position");
      return;
    case Phase::Reposition:
      if (checkReturnTriggers(in, true)) return;
      if (!in.reposition_active) transition(Phase::Explore, in.t_s, "re-position reached");
      return;
    case Phase::Paused:
      // Holding still costs energy and time: the return rules keep running.
      if (checkReturnTriggers(in, false)) return;
      return;
    case Phase::Homing: {
      const Eigen::Vector2d d = (in.p_W - home_W_).head<2>();
      if (d.norm() <= config_.home_radius_m) {
        transition(Phase::Landing, in.t_s, "at home: landing");
        landing_at_home_ = true;
      }
      return;
    }
    default:
      return;
  }
}

}  // namespace mcq::mission
