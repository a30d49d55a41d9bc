#include "dynamics/vehicle_simulator.hpp"

#include <algorithm>
#include <cmath>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "dynamics/allocation.hpp"
#include "dynamics/rotor_model.hpp"

namespace mcq::dynamics {
namespace {

// Layout of the CVODE state vector.
constexpr int kP = 0;    // p_W (3)
constexpr int kV = 3;    // v_W (3)
constexpr int kQ = 6;    // q_WB (w, x, y, z)
constexpr int kW = 10;   // w_B (3)
constexpr int kOm = 13;  // rotor speeds (8)
constexpr int kE = 21;   // energy drawn from the battery (J)
constexpr int kN = 22;

// Quantities derived while evaluating the right-hand side.
struct Derived {
  std::array<double, 8> rotor_power_W{};
  double total_power_W = 0.0;
  double thrust_N = 0.0;
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
};

Eigen::Quaterniond levelled(const Eigen::Quaterniond& q_WB) {
  const Eigen::Vector3d x_W = q_WB * Eigen::Vector3d::UnitX();
  const double yaw = std::atan2(x_W.y(), x_W.x());
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

void check(int flag, const char* what) {
  if (flag < 0) {
    throw DynamicsError(std::string("CVODE: ") + what + " failed (flag " + std::to_string(flag) + ")");
  }
}

}  // namespace

struct VehicleSimulator::Impl {
  Config cfg;
  const VehicleParams& p = cfg.vehicle;
  Eigen::Matrix3d J_B, J_B_inv;
  std::array<Eigen::Vector3d, 8> r_B;  // rotor hub positions

  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;

  std::array<double, 8> cmd{};
  double t_s = 0.0;
  double z_support_W = -std::numeric_limits<double>::infinity();
  bool is_landed = false;
  bool need_reinit = true;
  bool roots_armed = false;
  mutable bool outputs_dirty = true;  // energy/derived are computed on demand

  RigidBodyState state;
  mutable EnergyState energy;
  mutable Derived derived;
  Stats stats_acc;  // totals of earlier CVODE runs (counters reset on ReInit)

  explicit Impl(const Config& c) : cfg(c) {
    cfg.vehicle.validate();
    if (!(cfg.rel_tol > 0.0) || !(cfg.abs_tol > 0.0)) {
      throw DynamicsError("VehicleSimulator::Config: rel_tol and abs_tol must be > 0");
    }
    if (!(cfg.max_internal_step_s >= 0.0)) {
      throw DynamicsError("VehicleSimulator::Config: max_internal_step_s must be >= 0");
    }
    if (!(cfg.restart_threshold_rad_s >= 0.0)) {
      throw DynamicsError("VehicleSimulator::Config: restart_threshold_rad_s must be >= 0");
    }
    if (!std::isfinite(cfg.restart_initial_step_s)) {
      throw DynamicsError("VehicleSimulator::Config: restart_initial_step_s must be finite");
    }
    if (!(cfg.battery.initial_soc >= 0.0 && cfg.battery.initial_soc <= 1.0)) {
      throw DynamicsError("VehicleSimulator::Config: battery.initial_soc must be in [0, 1]");
    }
    J_B = p.inertia_kg_m2;
    J_B_inv = J_B.inverse();
    for (int i = 0; i < kNumRotors; ++i) r_B[static_cast<std::size_t>(i)] = rotorPosition_B(p, i);

    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(kN, ctx);
    if (y == nullptr) throw DynamicsError("CVODE: N_VNew_Serial failed");
    N_VConst(0.0, y);
    N_VGetArrayPointer(y)[kQ] = 1.0;
    const bool bdf = cfg.method == Method::kBdfNewtonDense;
    mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx);
    if (mem == nullptr) throw DynamicsError("CVODE: CVodeCreate failed");
    check(CVodeInit(mem, &Impl::rhs, 0.0, y), "CVodeInit");
    check(CVodeSetUserData(mem, this), "CVodeSetUserData");
    check(CVodeSStolerances(mem, cfg.rel_tol, cfg.abs_tol), "CVodeSStolerances");
    if (cfg.max_internal_step_s > 0.0) {
      check(CVodeSetMaxStep(mem, cfg.max_internal_step_s), "CVodeSetMaxStep");
    }
    check(CVodeSetMaxNumSteps(mem, 100000), "CVodeSetMaxNumSteps");
    if (bdf) {
      A = SUNDenseMatrix(kN, kN, ctx);
      LS = SUNLinSol_Dense(y, A, ctx);
      if (A == nullptr || LS == nullptr) throw DynamicsError("CVODE: dense solver creation failed");
      check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
    } else {
      NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
      if (NLS == nullptr) throw DynamicsError("CVODE: fixed-point solver creation failed");
      check(CVodeSetNonlinearSolver(mem, NLS), "CVodeSetNonlinearSolver");
    }
    energy.battery_capacity_J = p.battery.capacity_Wh * 3600.0;
    energy.soc = cfg.battery.initial_soc;
    reset(RigidBodyState{}, 0.0);
  }

  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    if (NLS != nullptr) SUNNonlinSolFree(NLS);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }

  double* data() { return N_VGetArrayPointer(y); }

  double clampOmega(double w) const { return std::clamp(w, p.omega_min_rad_s, p.omega_max_rad_s); }

  // Right-hand side of the full state: rigid body (Newton-Euler with rotor
  // angular momentum), first-order rotors and battery energy.
  void derivatives(const double* x, double* xd, Derived* out) const {
    double thrust_N = 0.0;
    Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();
    double h_rotor_z = 0.0;  // angular momentum of the rotors about z_B (relative to B)
    double power_W = p.battery.avionics_power_W;
    for (int i = 0; i < kNumRotors; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const double om = x[kOm + i];
      const double om_dot = rotorAcceleration_rad_s2(p, om, cmd[ui]);
      const RotorLoads l = rotorLoads(p, om, om_dot);
      const double s = spinDirection(i);
      thrust_N += l.thrust_N;  // paper Eq. 1 row 1
      // Thrust moment r_i x (0, 0, T_i): rows 2 and 3 of paper Eq. 1.
      tau_B.x() += r_B[ui].y() * l.thrust_N;
      tau_B.y() -= r_B[ui].x() * l.thrust_N;
      // Yaw: aerodynamic drag (paper Eq. 1 row 4) plus the reaction of
      // accelerating the rotor, -s_i J dOmega_i/dt (= -dh_rotor/dt).
      tau_B.z() -= s * l.motor_torque_Nm;
      h_rotor_z += s * p.rotor_inertia_kg_m2 * om;
      xd[kOm + i] = om_dot;
      power_W += l.electrical_power_W;
      if (out != nullptr) out->rotor_power_W[ui] = l.electrical_power_W;
    }
    xd[kE] = power_W;

    const Eigen::Quaterniond q(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]);
    const double g = p.atmosphere.g_m_s2;
    if (is_landed) {
      // Resting on the support: the floor carries the difference to the weight.
      for (int k = 0; k < kOm; ++k) xd[k] = 0.0;
      if (out != nullptr) {
        out->thrust_N = thrust_N;
        out->total_power_W = power_W;
        out->a_W.setZero();
        out->specific_force_B = q.normalized().conjugate() * Eigen::Vector3d(0.0, 0.0, g);
      }
      return;
    }
    const Eigen::Matrix3d R_WB = q.normalized().toRotationMatrix();
    const Eigen::Vector3d v_W(x[kV], x[kV + 1], x[kV + 2]);
    const Eigen::Vector3d w_B(x[kW], x[kW + 1], x[kW + 2]);
    const Eigen::Vector3d v_B = R_WB.transpose() * v_W;
    const Eigen::Vector3d F_B = Eigen::Vector3d(0.0, 0.0, thrust_N) -
                                p.bodyDrag_N_s_m().cwiseProduct(v_B);
    const Eigen::Vector3d a_W = R_WB * F_B / p.mass_kg - Eigen::Vector3d(0.0, 0.0, g);
    for (int k = 0; k < 3; ++k) {
      xd[kP + k] = v_W[k];
      xd[kV + k] = a_W[k];
    }
    // q_dot = 1/2 q (x) (0, w_B)
    xd[kQ + 0] = -0.5 * (q.x() * w_B.x() + q.y() * w_B.y() + q.z() * w_B.z());
    xd[kQ + 1] = 0.5 * (q.w() * w_B.x() + q.y() * w_B.z() - q.z() * w_B.y());
    xd[kQ + 2] = 0.5 * (q.w() * w_B.y() + q.z() * w_B.x() - q.x() * w_B.z());
    xd[kQ + 3] = 0.5 * (q.w() * w_B.z() + q.x() * w_B.y() - q.y() * w_B.x());
    // Euler with gyroscopic coupling of the spinning rotors:
    // J w_dot = tau - w x (J w + h_rotor).
    const Eigen::Vector3d H_B = J_B * w_B + Eigen::Vector3d(0.0, 0.0, h_rotor_z);
    const Eigen::Vector3d w_dot = J_B_inv * (tau_B - w_B.cross(H_B));
    for (int k = 0; k < 3; ++k) xd[kW + k] = w_dot[k];
    if (out != nullptr) {
      out->thrust_N = thrust_N;
      out->total_power_W = power_W;
      out->a_W = a_W;
      out->specific_force_B = F_B / p.mass_kg;
    }
  }

  static int rhs(realtype /*t*/, N_Vector x, N_Vector xd, void* user) {
    static_cast<const Impl*>(user)->derivatives(N_VGetArrayPointer(x), N_VGetArrayPointer(xd),
                                                nullptr);
    return 0;
  }

  double upwardThrustMinusWeight(const double* x) const {
    double thrust_N = 0.0;
    for (int i = 0; i < kNumRotors; ++i) {
      thrust_N += p.thrustCoefficient_N_s2() * x[kOm + i] * std::abs(x[kOm + i]);
    }
    const Eigen::Quaterniond q(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]);
    const double up = (q.normalized() * Eigen::Vector3d::UnitZ()).z();
    return thrust_N * up - p.weight_N();
  }

  // One event function whose meaning depends on the contact mode:
  // flying: height above the support (touchdown when it falls through 0);
  // landed: upward thrust minus weight (lift-off when it rises through 0).
  static int root(realtype /*t*/, N_Vector x, realtype* gout, void* user) {
    const auto* self = static_cast<const Impl*>(user);
    const double* xs = N_VGetArrayPointer(x);
    if (self->is_landed) {
      gout[0] = self->upwardThrustMinusWeight(xs);
    } else if (std::isfinite(self->z_support_W)) {
      gout[0] = xs[kP + 2] - self->z_support_W;
    } else {
      gout[0] = 1.0;
    }
    return 0;
  }

  // Event detection costs a g() evaluation per internal step: only armed
  // while a support height is set.
  void configureRoots() {
    const bool want = std::isfinite(z_support_W);
    if (want != roots_armed) {
      check(CVodeRootInit(mem, want ? 1 : 0, want ? &Impl::root : nullptr), "CVodeRootInit");
      roots_armed = want;
    }
    if (roots_armed) {
      check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
      int dir = is_landed ? 1 : -1;
      check(CVodeSetRootDirection(mem, &dir), "CVodeSetRootDirection");
    }
  }

  // Touchdown: inelastic contact, no sliding, legs level the vehicle.
  void touchDown() {
    double* x = data();
    x[kP + 2] = z_support_W;
    for (int k = 0; k < 3; ++k) {
      x[kV + k] = 0.0;
      x[kW + k] = 0.0;
    }
    const Eigen::Quaterniond q =
        levelled(Eigen::Quaterniond(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]).normalized());
    x[kQ] = q.w();
    x[kQ + 1] = q.x();
    x[kQ + 2] = q.y();
    x[kQ + 3] = q.z();
    is_landed = upwardThrustMinusWeight(x) <= 0.0;
    need_reinit = true;
  }

  void accumulateStats() {
    long nst = 0, nfe = 0, nfels = 0;
    CVodeGetNumSteps(mem, &nst);
    CVodeGetNumRhsEvals(mem, &nfe);
    if (LS != nullptr) CVodeGetNumLinRhsEvals(mem, &nfels);
    stats_acc.steps += nst;
    stats_acc.rhs_evals += nfe + nfels;
  }

  void reinit() {
    accumulateStats();
    double* x = data();
    const double n = std::sqrt(x[kQ] * x[kQ] + x[kQ + 1] * x[kQ + 1] + x[kQ + 2] * x[kQ + 2] +
                               x[kQ + 3] * x[kQ + 3]);
    for (int k = 0; k < 4; ++k) x[kQ + k] /= n;
    // CVODE restarts at order 1; starting from the step size it was about to
    // use (instead of its conservative estimate) saves most of the restart
    // cost. The error test still rejects the step if it is too long.
    double h0 = cfg.restart_initial_step_s;
    if (h0 < 0.0) {
      h0 = 0.0;
      CVodeGetCurrentStep(mem, &h0);
    }
    check(CVodeReInit(mem, t_s, y), "CVodeReInit");
    check(CVodeSetInitStep(mem, h0), "CVodeSetInitStep");  // 0: CVODE estimates
    configureRoots();
    need_reinit = false;
  }

  void reset(const RigidBodyState& s, double t0_s) {
    if (!s.p_W.allFinite() || !s.v_W.allFinite() || !s.w_B.allFinite() ||
        !s.q_WB.coeffs().allFinite() || s.q_WB.norm() < 1e-9 || !std::isfinite(t0_s)) {
      throw DynamicsError("VehicleSimulator::reset: state has non-finite or zero-norm fields");
    }
    double* x = data();
    const Eigen::Quaterniond q = s.q_WB.normalized();
    for (int k = 0; k < 3; ++k) {
      x[kP + k] = s.p_W[k];
      x[kV + k] = s.v_W[k];
      x[kW + k] = s.w_B[k];
    }
    x[kQ] = q.w();
    x[kQ + 1] = q.x();
    x[kQ + 2] = q.y();
    x[kQ + 3] = q.z();
    for (int i = 0; i < kNumRotors; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (!std::isfinite(s.omega_rad_s[ui])) {
        throw DynamicsError("VehicleSimulator::reset: omega_rad_s[" + std::to_string(i) +
                            "] is not finite");
      }
      x[kOm + i] = clampOmega(s.omega_rad_s[ui]);
      cmd[ui] = x[kOm + i];
    }
    x[kE] = 0.0;
    t_s = t0_s;
    is_landed = false;
    if (std::isfinite(z_support_W) && x[kP + 2] <= z_support_W) touchDown();
    need_reinit = true;
    updateOutputs();
  }

  void setSupport(double z_W) {
    if (std::isnan(z_W) || z_W == std::numeric_limits<double>::infinity()) {
      throw DynamicsError("VehicleSimulator::setSupportHeight: z_W must be finite or -infinity");
    }
    if (z_W == z_support_W) return;
    z_support_W = z_W;
    if (!std::isfinite(z_W)) {
      is_landed = false;
    } else if (is_landed || data()[kP + 2] <= z_W) {
      touchDown();  // the floor moved under a resting vehicle, or rose into a flying one
    }
    need_reinit = true;
    updateOutputs();
  }

  void step(double dt_s) {
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
      throw DynamicsError("VehicleSimulator::step: dt_s must be finite and > 0, got " +
                          std::to_string(dt_s));
    }
    const double t_end = t_s + dt_s;
    if (need_reinit) reinit();
    check(CVodeSetStopTime(mem, t_end), "CVodeSetStopTime");
    for (;;) {
      realtype t_ret = t_s;
      const int flag = CVode(mem, t_end, y, &t_ret, CV_NORMAL);
      check(flag, "CVode");
      t_s = t_ret;
      if (flag != CV_ROOT_RETURN) break;
      ++stats_acc.events;
      if (is_landed) {
        is_landed = false;  // lift-off
        need_reinit = true;
      } else {
        touchDown();
      }
      if (t_s >= t_end) break;
      reinit();
      check(CVodeSetStopTime(mem, t_end), "CVodeSetStopTime");
    }
    t_s = t_end;
    updateOutputs();
  }

  // The state is copied out after every change; power, specific force and
  // state of charge need a right-hand-side evaluation and are made lazily.
  void updateOutputs() {
    const double* x = data();
    state.p_W = Eigen::Vector3d(x[kP], x[kP + 1], x[kP + 2]);
    state.v_W = Eigen::Vector3d(x[kV], x[kV + 1], x[kV + 2]);
    state.q_WB = Eigen::Quaterniond(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]).normalized();
    state.w_B = Eigen::Vector3d(x[kW], x[kW + 1], x[kW + 2]);
    for (int i = 0; i < kNumRotors; ++i) state.omega_rad_s[static_cast<std::size_t>(i)] = x[kOm + i];
    outputs_dirty = true;
  }

  void refreshDerived() const {
    if (!outputs_dirty) return;
    const double* x = N_VGetArrayPointer(y);
    std::array<double, kN> xd{};
    derivatives(x, xd.data(), &derived);
    energy.rotor_power_W = derived.rotor_power_W;
    energy.total_power_W = derived.total_power_W;
    energy.energy_used_J = x[kE];
    energy.soc = std::clamp(cfg.battery.initial_soc - x[kE] / energy.battery_capacity_J, 0.0, 1.0);
    outputs_dirty = false;
  }
};

VehicleSimulator::VehicleSimulator() : VehicleSimulator(Config{}) {}
VehicleSimulator::VehicleSimulator(const Config& config) : impl_(std::make_unique<Impl>(config)) {}
VehicleSimulator::~VehicleSimulator() = default;
VehicleSimulator::VehicleSimulator(VehicleSimulator&&) noexcept = default;
VehicleSimulator& VehicleSimulator::operator=(VehicleSimulator&&) noexcept = default;

void VehicleSimulator::reset(const RigidBodyState& state, double t_s) { impl_->reset(state, t_s); }

bool VehicleSimulator::setRotorCommand(const std::array<double, 8>& omega_cmd_rad_s) {
  for (double w : omega_cmd_rad_s) {
    if (!std::isfinite(w)) return false;
  }
  std::array<double, 8> clamped{};
  for (std::size_t i = 0; i < clamped.size(); ++i) clamped[i] = impl_->clampOmega(omega_cmd_rad_s[i]);
  if (clamped != impl_->cmd) {
    double max_change = 0.0;
    for (std::size_t i = 0; i < clamped.size(); ++i) {
      max_change = std::max(max_change, std::abs(clamped[i] - impl_->cmd[i]));
    }
    impl_->cmd = clamped;
    // The right-hand side jumps: restart CVODE's history if the jump is large.
    if (max_change > impl_->cfg.restart_threshold_rad_s) impl_->need_reinit = true;
    impl_->outputs_dirty = true;  // power depends on the command
  }
  return true;
}

const std::array<double, 8>& VehicleSimulator::rotorCommand() const { return impl_->cmd; }
void VehicleSimulator::step(double dt_s) { impl_->step(dt_s); }
const RigidBodyState& VehicleSimulator::state() const { return impl_->state; }
const EnergyState& VehicleSimulator::energy() const {
  impl_->refreshDerived();
  return impl_->energy;
}
double VehicleSimulator::time_s() const { return impl_->t_s; }
Eigen::Vector3d VehicleSimulator::specificForce_B() const {
  impl_->refreshDerived();
  return impl_->derived.specific_force_B;
}
Eigen::Vector3d VehicleSimulator::acceleration_W() const {
  impl_->refreshDerived();
  return impl_->derived.a_W;
}
void VehicleSimulator::setSupportHeight(double z_W) { impl_->setSupport(z_W); }
void VehicleSimulator::setAirDensity(double rho_kg_m3) {
  if (!std::isfinite(rho_kg_m3) || rho_kg_m3 <= 0.0)
    throw DynamicsError("VehicleSimulator::setAirDensity: density must be finite and > 0 kg/m^3, got " +
                        std::to_string(rho_kg_m3));
  impl_->cfg.vehicle.atmosphere.rho_kg_m3 = rho_kg_m3;
}
double VehicleSimulator::airDensity() const { return impl_->p.atmosphere.rho_kg_m3; }
double VehicleSimulator::supportHeight() const { return impl_->z_support_W; }
bool VehicleSimulator::landed() const { return impl_->is_landed; }
const VehicleSimulator::Config& VehicleSimulator::config() const { return impl_->cfg; }

VehicleSimulator::Stats VehicleSimulator::stats() const {
  Stats s = impl_->stats_acc;
  long nst = 0, nfe = 0, nfels = 0;
  CVodeGetNumSteps(impl_->mem, &nst);
  CVodeGetNumRhsEvals(impl_->mem, &nfe);
  if (impl_->LS != nullptr) CVodeGetNumLinRhsEvals(impl_->mem, &nfels);
  s.steps += nst;
  s.rhs_evals += nfe + nfels;
  return s;
}

}  // namespace mcq::dynamics
