// Full lidar scan (16 x 1800 rays, Embree rtcIntersect16) in the default world
// and in a straight 5 m-radius tube; plus the world queries the simulator calls
// at 200 Hz. Run: bench_lidar --benchmark_repetitions=10
#include <benchmark/benchmark.h>

#include "sensors/lidar.hpp"
#include "world/world.hpp"

using namespace mcq;

namespace {

const world::World& defaultWorld() {
  static const world::World w = world::World::fromYaml(std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/lava-tube.yaml");
  return w;
}

const world::World& straightWorld() {
  static const world::World w = [] {
    world::WorldSpec s;
    s.name = "straight-r5";
    s.nodes = {{"sky", {0, 0, 0}}, {"end", {100, 0, 0}}};
    s.tubes = {{"sky", "end", 5.0, 5.0}};
    s.skylight = "sky";
    s.start_pos_W = {50, 0, 0};
    return world::World::fromSpec(s);
  }();
  return w;
}

void scanIn(benchmark::State& state, const world::World& w) {
  sensors::Lidar lidar({}, w.mesh());
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.translation() = w.startPosition();
  T_W_B.linear() = Eigen::AngleAxisd(w.startYaw(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d T_W_L = sensors::lidarPose(T_W_B);
  std::vector<sensors::LidarPoint> pts;
  for (auto _ : state) {
    lidar.scan(T_W_L, pts);
    benchmark::DoNotOptimize(pts.data());
  }
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["triangles"] = static_cast<double>(w.mesh().triangles.size());
}

void BM_LidarScanDefaultWorld(benchmark::State& state) { scanIn(state, defaultWorld()); }
void BM_LidarScanStraightTubeR5(benchmark::State& state) { scanIn(state, straightWorld()); }

void BM_DistanceToSurfaceDefaultWorld(benchmark::State& state) {
  const world::World& w = defaultWorld();
  Eigen::Vector3d p = w.startPosition();
  double sum = 0.0;
  int i = 0;
  for (auto _ : state) {
    p.x() = w.startPosition().x() + 0.01 * (i++ % 500);  // walk along the tube
    sum += w.distanceToSurface(p);
  }
  benchmark::DoNotOptimize(sum);
}

void BM_IsFreeDefaultWorld(benchmark::State& state) {
  const world::World& w = defaultWorld();
  Eigen::Vector3d p = w.startPosition();
  int i = 0, n = 0;
  for (auto _ : state) {
    p.x() = w.startPosition().x() + 0.01 * (i++ % 500);
    n += w.isFree(p);
  }
  benchmark::DoNotOptimize(n);
}

}  // namespace

BENCHMARK(BM_LidarScanDefaultWorld)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LidarScanStraightTubeR5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DistanceToSurfaceDefaultWorld)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IsFreeDefaultWorld)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
