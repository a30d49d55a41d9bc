// The whole simulator step (dynamics at 200 Hz, lidar at 10 Hz, contact
// checks) without DDS, in the default lava-tube world, hovering and flying
// forward: simulated seconds per wall second (target >= 50x).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "engine/simulation.hpp"

namespace {

void BM_SimulatorOneSimulatedSecond(benchmark::State& state) {
  auto world = std::make_shared<const mcq::world::World>(
      mcq::world::World::fromYaml(std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/lava-tube.yaml"));
  mcq::sim::SimulationConfig cfg;
  mcq::sim::Simulation sim(cfg, world);
  // A small altitude hold (on the true state: this measures the simulator,
  // not a controller) keeps the vehicle hovering 1.5 m above the floor,
  // inside the tube, so every scan sees the cave.
  const double hover = cfg.vehicle.vehicle.hoverOmega_rad_s();
  const double z_ref = sim.truth().p_W.z() + 1.5;
  std::array<double, 8> omega;
  double simulated = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 200; ++i) {  // 1 s of simulated time
      const auto& s = sim.truth();
      const double a = 1.0 + 0.5 * (z_ref - s.p_W.z()) - 0.8 * s.v_W.z();
      omega.fill(hover * std::sqrt(std::max(0.2, a)));
      sim.applyCommand(omega);
      sim.advance();
      benchmark::DoNotOptimize(sim.estimate());
    }
    simulated += 1.0;
  }
  state.counters["rt_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["scans"] = static_cast<double>(sim.scanSeq());
  state.counters["points_last_scan"] = static_cast<double>(sim.scan().size());
  state.counters["z_err_m"] = sim.truth().p_W.z() - z_ref;
}
BENCHMARK(BM_SimulatorOneSimulatedSecond)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
