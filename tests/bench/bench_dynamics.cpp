// Real-time factor of the MCQ dynamics at 200 Hz lockstep (5 ms steps).
// Counter "rt_factor" = simulated seconds per CPU second.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <benchmark/benchmark.h>
#include <Eigen/Dense>

#include "dynamics/allocation.hpp"
#include "dynamics/vehicle_simulator.hpp"

namespace {

using mcq::dynamics::RigidBodyState;
using mcq::dynamics::VehicleParams;
using mcq::dynamics::VehicleSimulator;

constexpr double kDt = 0.005;

// method: 0 BDF + dense Newton, 1 Adams + fixed point (library default).
// restart: 0 restart CVODE at every command change (library default, exact
// zero-order hold), 1 never restart on command changes (keeps the history).
VehicleSimulator::Config config(int method, int restart) {
  VehicleSimulator::Config c;
  c.method = method == 0 ? VehicleSimulator::Method::kBdfNewtonDense
                         : VehicleSimulator::Method::kAdamsFixedPoint;
  c.restart_threshold_rad_s = restart == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return c;
}

const char* methodName(int method) { return method == 0 ? "bdf_dense" : "adams_fixedpoint"; }
const char* restartName(int restart) { return restart == 0 ? "restart" : "keep_history"; }

RigidBodyState hoverState(const VehicleSimulator& sim) {
  RigidBodyState s;
  s.p_W.z() = 5.0;
  s.omega_rad_s.fill(sim.config().vehicle.hoverOmega_rad_s());
  return s;
}

void report(benchmark::State& st, const VehicleSimulator& sim) {
  st.counters["rt_factor"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * kDt, benchmark::Counter::kIsRate);
  const auto stats = sim.stats();
  st.counters["cvode_steps_per_step"] =
      static_cast<double>(stats.steps) / static_cast<double>(st.iterations());
  st.counters["rhs_per_step"] =
      static_cast<double>(stats.rhs_evals) / static_cast<double>(st.iterations());
  st.SetLabel(std::string(methodName(static_cast<int>(st.range(0)))) + "," +
              restartName(static_cast<int>(st.range(1))));
}

// Constant hover command: CVODE keeps its history between steps.
void BM_DynamicsHover200Hz(benchmark::State& st) {
  VehicleSimulator sim(config(static_cast<int>(st.range(0)), static_cast<int>(st.range(1))));
  sim.reset(hoverState(sim));
  for (auto _ : st) {
    sim.step(kDt);
    benchmark::DoNotOptimize(sim.state().p_W.data());
  }
  report(st, sim);
}

// Minimal geometric controller (bench-only, not the flight controller): keeps
// the vehicle flying a 2 m circle while yawing at 0.3 rad/s, so every 5 ms
// step carries a new, realistic rotor command.
class BenchController {
 public:
  explicit BenchController(const VehicleParams& p) : p_(p) {
    const Eigen::Matrix<double, 4, 8> A = mcq::dynamics::allocationMatrix(p);
    A_pinv_ = A.transpose() * (A * A.transpose()).inverse();
  }

  std::array<double, 8> command(const RigidBodyState& s, double t_s) const {
    const double w_ref = 2.0 * M_PI / 20.0;
    const Eigen::Vector3d p_ref(2.0 * std::cos(w_ref * t_s), 2.0 * std::sin(w_ref * t_s), 5.0);
    const Eigen::Vector3d v_ref(-2.0 * w_ref * std::sin(w_ref * t_s),
                                2.0 * w_ref * std::cos(w_ref * t_s), 0.0);
    const double yaw_ref = 0.3 * t_s;
    const Eigen::Vector3d a_des = 1.0 * (p_ref - s.p_W) + 1.6 * (v_ref - s.v_W) +
                                  Eigen::Vector3d(0.0, 0.0, p_.atmosphere.g_m_s2);
    const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
    const double thrust_N = p_.mass_kg * a_des.dot(R.col(2));
    const Eigen::Vector3d zb = a_des.normalized();
    const Eigen::Vector3d xc(std::cos(yaw_ref), std::sin(yaw_ref), 0.0);
    const Eigen::Vector3d yb = zb.cross(xc).normalized();
    Eigen::Matrix3d Rd;
    Rd.col(0) = yb.cross(zb);
    Rd.col(1) = yb;
    Rd.col(2) = zb;
    const Eigen::Matrix3d E = 0.5 * (Rd.transpose() * R - R.transpose() * Rd);
    const Eigen::Vector3d e_R(E(2, 1), E(0, 2), E(1, 0));
    const Eigen::Vector3d tau = p_.inertia_kg_m2 * (-36.0 * e_R - 8.4 * s.w_B);
    const Eigen::Vector4d wrench(thrust_N, tau.x(), tau.y(), tau.z());
    const Eigen::Matrix<double, 8, 1> w2 = A_pinv_ * wrench;
    std::array<double, 8> cmd{};
    for (int i = 0; i < 8; ++i) cmd[static_cast<std::size_t>(i)] = std::sqrt(std::max(w2[i], 0.0));
    return cmd;
  }

 private:
  VehicleParams p_;
  Eigen::Matrix<double, 8, 4> A_pinv_;
};

// Flies the controlled manoeuvre for duration_s; returns the final state.
RigidBodyState flyManoeuvre(VehicleSimulator& sim, const BenchController& ctrl,
                            const RigidBodyState& s0, double duration_s) {
  sim.reset(s0);
  const long n = std::lround(duration_s / kDt);
  for (long k = 0; k < n; ++k) {
    sim.setRotorCommand(ctrl.command(sim.state(), sim.time_s()));
    sim.step(kDt);
  }
  return sim.state();
}

void BM_DynamicsManoeuvre200Hz(benchmark::State& st) {
  const VehicleSimulator::Config cfg =
      config(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  RigidBodyState s0;
  s0.p_W = {2.0, 0.0, 5.0};
  s0.omega_rad_s.fill(cfg.vehicle.hoverOmega_rad_s());
  const BenchController ctrl(cfg.vehicle);

  // Accuracy (untimed): 20 s of the manoeuvre against a reference with tight
  // tolerances, BDF + dense Newton and a CVODE restart at every command.
  VehicleSimulator::Config ref_cfg = config(0, 0);
  ref_cfg.rel_tol = 1e-10;
  ref_cfg.abs_tol = 1e-12;
  VehicleSimulator ref(ref_cfg);
  VehicleSimulator probe(cfg);
  const RigidBodyState r = flyManoeuvre(ref, ctrl, s0, 20.0);
  const RigidBodyState a = flyManoeuvre(probe, ctrl, s0, 20.0);
  st.counters["pos_err_20s_m"] = (a.p_W - r.p_W).norm();
  st.counters["att_err_20s_rad"] = a.q_WB.angularDistance(r.q_WB);

  VehicleSimulator sim(cfg);
  sim.reset(s0);
  double max_dev_m = 0.0;
  for (auto _ : st) {
    // restart the 60 s manoeuvre so the benchmark never leaves its regime
    if (sim.time_s() >= 60.0) sim.reset(s0);
    sim.setRotorCommand(ctrl.command(sim.state(), sim.time_s()));
    sim.step(kDt);
    max_dev_m = std::max(max_dev_m, std::abs(sim.state().p_W.z() - 5.0));
  }
  report(st, sim);
  st.counters["max_alt_dev_m"] = max_dev_m;
}

}  // namespace

// Args: {method, restart} as in config(); {1, 0} is the library default.
BENCHMARK(BM_DynamicsHover200Hz)->Args({1, 0})->Args({0, 0});
BENCHMARK(BM_DynamicsManoeuvre200Hz)->Args({1, 0})->Args({1, 1})->Args({0, 0})->Args({0, 1});
BENCHMARK_MAIN();
