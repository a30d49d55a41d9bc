// The APF's two evaluations on a simulated scan, cropped to 4 m around the
// lidar as the flight stack crops it: F_r at the vehicle (repulsiveForce, every
// 200 Hz step on a path) and a hold's equilibrium (holdEquilibrium, once per
// scan while holding). Scans from the simulated VLP-16 on the axis of straight
// smooth tubes of radius 3 m (the test world) and 2.5 m, and 0.5 m off the
// axis of the 3 m one. Run: bench_potential_field --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <memory>

#include "control/potential_field.hpp"
#include "sensors/lidar.hpp"
#include "world/world.hpp"

using namespace mcq;

namespace {

// Points relative to the lidar within 4 m of it.
std::vector<Eigen::Vector3f> scanRel(double radius_m, double y_m) {
  world::WorldSpec s;
  s.name = "tube";
  s.nodes = {{"a", {0, 0, 0}}, {"b", {40, 0, 0}}};
  s.tubes = {{"a", "b", radius_m, radius_m}};
  s.skylight = "a";
  s.start_pos_W = {20, 0, 0};
  const world::World w = world::World::fromSpec(s);
  sensors::LidarConfig lc;
  lc.threads = 1;
  sensors::Lidar lidar(lc, w.mesh());
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.translation() = Eigen::Vector3d(20, y_m, -0.15);  // the lidar on the axis height
  std::vector<sensors::LidarPoint> pts;
  lidar.scan(sensors::lidarPose(T_W_B), pts);
  std::vector<Eigen::Vector3f> rel;
  for (const auto& p : pts) {
    const Eigen::Vector3f q(p.x, p.y, p.z);
    if (q.squaredNorm() <= 16.f) rel.push_back(q);
  }
  return rel;
}

void repulsion(benchmark::State& state, double radius_m, double y_m) {
  const auto rel = scanRel(radius_m, y_m);
  const control::PotentialField apf;
  for (auto _ : state) benchmark::DoNotOptimize(apf.repulsiveForce(rel));
  state.counters["points"] = static_cast<double>(rel.size());
}

void equilibrium(benchmark::State& state, double radius_m, double y_m) {
  const auto rel = scanRel(radius_m, y_m);
  const control::PotentialField apf;
  control::HoldEquilibrium h;
  for (auto _ : state) {
    h = apf.holdEquilibrium(Eigen::Vector3d::Zero(), rel);
    benchmark::DoNotOptimize(h);
  }
  state.counters["points"] = static_cast<double>(rel.size());
  state.counters["iterations"] = h.iterations;
  state.counters["offset_m"] = h.repulsive_W.norm();
}

}  // namespace

BENCHMARK_CAPTURE(repulsion, tube_r3_axis, 3.0, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(repulsion, tube_r3_off_0_5, 3.0, 0.5)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(repulsion, tube_r2_5_axis, 2.5, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(equilibrium, tube_r3_axis, 3.0, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(equilibrium, tube_r3_off_0_5, 3.0, 0.5)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(equilibrium, tube_r2_5_axis, 2.5, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
