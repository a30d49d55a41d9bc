// Real-time factor of the MCQ dynamics at 200 Hz lockstep (5 ms steps).
// Counter "rt_factor" = simulated seconds per wall second.
#include <cmath>

#include <benchmark/benchmark.h>

#include "dynamics/vehicle_simulator.hpp"

namespace {

using mcq::dynamics::RigidBodyState;
using mcq::dynamics::VehicleSimulator;

constexpr double kDt = 0.005;

VehicleSimulator::Config config(int method) {
  VehicleSimulator::Config c;
  c.method = method == 0 ? VehicleSimulator::Method::kBdfNewtonDense
                         : VehicleSimulator::Method::kAdamsFixedPoint;
  return c;
}

const char* methodName(int method) { return method == 0 ? "bdf_dense" : "adams_fixedpoint"; }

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
  st.SetLabel(methodName(static_cast<int>(st.range(0))));
}

// Constant hover command: CVODE keeps its history between steps.
void BM_DynamicsHover200Hz(benchmark::State& st) {
  VehicleSimulator sim(config(static_cast<int>(st.range(0))));
  sim.reset(hoverState(sim));
  for (auto _ : st) {
    sim.step(kDt);
    benchmark::DoNotOptimize(sim.state().p_W.data());
  }
  report(st, sim);
}

// A new command every step (as from a controller): small attitude/yaw
// excitation around hover, so every step restarts CVODE (ReInit).
void BM_DynamicsManoeuvre200Hz(benchmark::State& st) {
  VehicleSimulator sim(config(static_cast<int>(st.range(0))));
  sim.reset(hoverState(sim));
  const double wh = sim.config().vehicle.hoverOmega_rad_s();
  std::array<double, 8> cmd{};
  long k = 0;
  for (auto _ : st) {
    const double t = static_cast<double>(k++) * kDt;
    for (int i = 0; i < 8; ++i) {
      const double phase = 0.7 * i;
      cmd[static_cast<std::size_t>(i)] =
          wh * (1.0 + 0.03 * std::sin(2.0 * M_PI * 0.5 * t + phase) + (i % 2 == 0 ? 0.01 : -0.01));
    }
    sim.setRotorCommand(cmd);
    sim.step(kDt);
    benchmark::DoNotOptimize(sim.state().p_W.data());
  }
  report(st, sim);
}

}  // namespace

BENCHMARK(BM_DynamicsHover200Hz)->Arg(0)->Arg(1);
BENCHMARK(BM_DynamicsManoeuvre200Hz)->Arg(0)->Arg(1);
BENCHMARK_MAIN();
