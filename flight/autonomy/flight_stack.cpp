#include "autonomy/flight_stack.hpp"

#include <algorithm>

namespace mcq::autonomy {

namespace {
ReferenceGeneratorConfig referenceConfig(const FlightStackConfig& c) {
  ReferenceGeneratorConfig r;
  r.apf = c.apf;
  r.crop_m = c.apf_crop_m;
  r.hold_at_equilibrium = c.apf_hold_at_equilibrium;
  r.from_sensor = c.apf_from_sensor;
  return r;
}
}  // namespace

FlightStack::FlightStack(const FlightStackConfig& config)
    : executive_(config),
      reference_(referenceConfig(config)),
      controller_(config.controller),
      record_(config.near_hover_speed_m_s) {}

mission::PlanDecision FlightStack::offerPlan(const mission::MissionPlan& plan, double t_s) {
  auto d = executive_.offerPlan(plan, t_s);
  if (d.accepted) controller_.setMaxSpeed(plan.max_speed_m_s);
  return d;
}

void FlightStack::restore(const FlightStackState& s) {
  executive_.restore(s.executive);
  record_.restore(s.record);
  if (executive_.supervisor().hasPlan()) controller_.setMaxSpeed(executive_.supervisor().plan().max_speed_m_s);
  controller_.reset();
  record_.controllerReset();
  reference_.reset();
  prev_step_t_s_ = -1.0;
}

void FlightStack::onScan(double t_s, const std::vector<Eigen::Vector3f>& points_W, const Eigen::Vector3d& origin_W) {
  executive_.scanIn(t_s);
  reference_.onScan(points_W, origin_W, executive_.hasEstimate() ? &executive_.lastEstimate().p_W : nullptr);
}

std::array<double, 8> FlightStack::step(const VehicleEstimate& est) {
  const double dt_s = prev_step_t_s_ < 0 ? 0.005 : std::max(0.0, est.t_s - prev_step_t_s_);
  prev_step_t_s_ = est.t_s;
  // The statistics are of the phase flown since the last step (before this
  // step's decisions).
  record_.onStep(est, dt_s, executive_.exploringWithFrontiers());
  const MissionExecutive::Decision d = executive_.update(est, dt_s);
  if (d.took_off || d.rotors_off) {
    controller_.reset();
    record_.controllerReset();
  }
  if (d.took_off) reference_.reset();
  if (d.rotors_off) return {};

  const Reference r = reference_.reference(executive_.request(est), est, dt_s);
  control::FlightController::Input ci;
  ci.t_s = est.t_s;
  ci.p_W = est.p_W;
  ci.v_W = est.v_W;
  ci.q_WB = est.q_WB;
  ci.w_B = est.w_B;
  ci.p_ref_W = r.p_W;
  ci.v_ref_W = r.v_W;
  ci.yaw_ref_rad = r.yaw_rad;
  p_ref_W_ = ci.p_ref_W;
  const auto omega = controller_.update(ci);
  record_.onControl(controller_);
  return omega;
}

FlightStatus FlightStack::status() const {
  FlightStatus s;
  executive_.fill(s);
  record_.fill(s);
  s.p_ref_W = p_ref_W_;
  return s;
}

}  // namespace mcq::autonomy
