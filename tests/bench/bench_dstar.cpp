// D*+ incremental repair vs A* from scratch on the same changed map.
// Map: a 60 m synthetic lava tube (radius 4 m, gently winding, 0.2 m voxels,
// occupied wall shell, closed ends). The vehicle is at x = 10 m, the goal at
// x = 55 m. A "scan" then reports the keys of a 3 m cube 3 m ahead of the
// vehicle (3375 keys, all re-observed), in which an obstacle appears, and the
// vehicle moves 0.8 m. Argument 0: a 0.4 m rock on the wall beside the path
// (typical); 1: a 0.7 m boulder near the tube axis that closes most of the
// flyable cross-section (the path must be rebuilt around it: worst case);
// 2: the same boulder 5 m before the goal (changes near the goal invalidate
// most of a backward search tree: D* Lite's other bad case).
//   BM_DStarRepair      updateCells(scan) + replan(moved start)   (manual: thread CPU time);
//                       counters astar_scratch_ms / speedup: A* from scratch on
//                       the same changed map in the same iterations, same clock
//   BM_AStarFromScratch A* with its cost layer built from the changed map
//   BM_AStarSearchOnly  A* on an already built cost layer of the changed map
//   BM_DStarFreshSearch D*+ new search on the changed map (layer held)
//   BM_DStarInitialPlan D*+ first plan (cost layer + full search)
//   BM_DStarNewGoal     D*+ plan() to a new goal on the map it already holds
//   BM_CostLayerBuild   cost layer alone
//   BM_Resolution       build + A* search at 0.2 / 0.4 / 0.8 m (resolution choice)
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>

#include <sys/resource.h>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "planner/astar.hpp"
#include "planner/dstar_plus.hpp"

namespace {
using mcq::planner::AStarPlanner;
using mcq::planner::CostMap;
using mcq::planner::DStarPlus;
using mcq::planner::Path;
using Eigen::Vector3d;

constexpr double kLength = 60.0, kRadius = 4.0, kWall = 0.4;

double centreY(double x) { return 2.0 * std::sin(2.0 * M_PI * x / 30.0); }

struct Scene {
  octomap::OcTree tree{0.2};
  Vector3d start{10.0, centreY(10.0), 0.0};
  Vector3d moved{10.8, centreY(10.8), 0.0};
  Vector3d goal{55.0, centreY(55.0), 0.0};
  std::vector<octomap::OcTreeKey> scan_keys;
  std::vector<float> before, after;  // log-odds of scan_keys before / after the scan

  explicit Scene(int kind) {
    const double r = tree.getResolution();
    for (double x = -kWall + 0.5 * r; x < kLength + kWall; x += r)
      for (double y = -6.5; y < 6.5; y += r)
        for (double z = -kRadius - kWall; z < kRadius + kWall; z += r) {
          const double yc = y + 0.5 * r, zc = z + 0.5 * r;
          const double d = std::hypot(yc - centreY(x), zc);
          const bool cap = x < 0.0 || x > kLength;
          if (d >= kRadius + kWall) continue;  // outside: unknown
          const bool occ = cap || d >= kRadius;
          tree.setNodeValue(tree.coordToKey(x, yc, zc), occ ? 2.0f : -2.0f);
        }
    // The scan: a 3 m cube ahead of the vehicle; a boulder of radius 0.7 m
    // at its centre becomes occupied, the rest is re-observed free.
    const Vector3d b = kind == 0   ? Vector3d(13.0, centreY(13.0) + 3.4, -1.4)
                       : kind == 1 ? Vector3d(13.0, centreY(13.0) + 0.8, -0.6)
                                   : Vector3d(50.0, centreY(50.0) + 0.8, -0.6);
    const double rb = kind == 0 ? 0.4 : 0.7;
    for (double x = b.x() - 1.5 + 0.1; x < b.x() + 1.5; x += r)
      for (double y = b.y() - 1.5 + 0.1; y < b.y() + 1.5; y += r)
        for (double z = b.z() - 1.5 + 0.1; z < b.z() + 1.5; z += r) {
          const octomap::OcTreeKey k = tree.coordToKey(x, y, z);
          const octomap::OcTreeNode* n = tree.search(k);
          if (n == nullptr) continue;  // only known voxels (no deletes needed to revert)
          scan_keys.push_back(k);
          before.push_back(n->getLogOdds());
          const bool boulder = (Vector3d(x, y, z) - b).norm() < rb;
          after.push_back(boulder ? 2.0f : n->getLogOdds());
        }
  }
  void applyScan() {
    for (std::size_t i = 0; i < scan_keys.size(); ++i) tree.setNodeValue(scan_keys[i], after[i]);
  }
  void revertScan() {
    for (std::size_t i = 0; i < scan_keys.size(); ++i) tree.setNodeValue(scan_keys[i], before[i]);
  }
};

// Thread CPU time: the machine is shared, so wall time would mostly measure
// the other processes. Compare with the "CPU" column of the A* rows.
double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Scene& scene(int kind) {
  static Scene rock(0), boulder(1), near_goal(2);
  return kind == 0 ? rock : kind == 1 ? boulder : near_goal;
}

DStarPlus::Config dsConfig() { return DStarPlus::Config{}; }
AStarPlanner::Config asConfig() { return AStarPlanner::Config{}; }

// Argument 1 = 1 (steady state): before the timed repair the planner has
// searched once on a map like this (here: the changed map), so its node table
// and queue have their working size, as in flight where a planner keeps its
// tables from search to search; 0 (cold): a planner whose tables must grow
// during the repair (page faults of fresh memory, ~10 us each here).
// Argument 2 = 1: the forward search from the start may end the repair
// (DStarPlus::Config::forward_budget, the default); 0: plain D* Lite loop
// (forward_budget = 0, the code before it), for an A/B in one process.
void BM_DStarRepair(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  DStarPlus::Config cfg = dsConfig();
  if (state.range(2) == 0) cfg.forward_budget = 0;
  DStarPlus base(cfg);
  Path p;
  if (state.range(1) == 1) {
    s.applyScan();
    if (!base.plan(s.tree, s.moved, s.goal, p)) throw std::runtime_error(base.lastStats().reason);
    s.revertScan();
    base.resetMap();
  }
  if (!base.plan(s.tree, s.start, s.goal, p)) throw std::runtime_error(base.lastStats().reason);
  double cost = 0.0;
  std::size_t expanded = 0, forward_expanded = 0, vertex_updates = 0, cells = 0;
  double update_ms = 0.0, astar_ms = 0.0, repair_ms = 0.0, faults = 0.0;
  // Kept across iterations, like BM_AStarFromScratch: its layer's memory is
  // reused (steady state), as the D*+ planner's is in the steady-state case.
  AStarPlanner as(AStarPlanner::Config{});
  bool fresh = false;
  for (auto _ : state) {
    DStarPlus ds = base.forkWithLayerCopy();  // untimed: the planner state before the scan
    s.applyScan();
    rusage ru0{}, ru1{};
    getrusage(RUSAGE_THREAD, &ru0);
    const double t0 = cpuSeconds();
    ds.updateCells(s.tree, s.scan_keys);
    const double tu = cpuSeconds();
    update_ms += 1e3 * (tu - t0);
    vertex_updates = ds.lastStats().vertex_updates;
    cells = ds.lastStats().cells_changed;
    const bool ok = ds.replan(s.moved, p);
    const double t1 = cpuSeconds();
    getrusage(RUSAGE_THREAD, &ru1);
    faults += static_cast<double>(ru1.ru_minflt - ru0.ru_minflt);
    if (!ok) throw std::runtime_error("repair failed: " + ds.lastStats().reason);
    fresh = ds.lastStats().full_search;
    state.SetIterationTime(t1 - t0);
    expanded = ds.lastStats().expanded;
    forward_expanded = ds.lastStats().forward_expanded;
    cost = p.cost;
    // The baseline on the same changed map, timed the same way (untimed for
    // the benchmark itself): A* with a cost layer built from scratch.
    Path pa;
    const double a0 = cpuSeconds();
    if (!as.plan(s.tree, s.moved, s.goal, pa)) throw std::runtime_error(as.lastStats().reason);
    astar_ms += 1e3 * (cpuSeconds() - a0);
    repair_ms += 1e3 * (t1 - t0);
    if (std::fabs(pa.cost - p.cost) > 1e-9 * pa.cost)
      throw std::runtime_error("D*+ repair and A* disagree on the path cost");
    s.revertScan();
  }
  state.counters["astar_scratch_ms"] = astar_ms / static_cast<double>(state.iterations());
  state.counters["speedup"] = astar_ms / repair_ms;
  state.counters["page_faults"] = faults / static_cast<double>(state.iterations());
  state.counters["expanded"] = static_cast<double>(expanded);
  state.counters["forward_expanded"] = static_cast<double>(forward_expanded);
  state.counters["vertex_updates"] = static_cast<double>(vertex_updates);
  state.counters["cells_changed"] = static_cast<double>(cells);
  state.counters["scan_keys"] = static_cast<double>(s.scan_keys.size());
  state.counters["path_cost"] = cost;
  state.counters["fresh_search"] = fresh ? 1.0 : 0.0;
  state.counters["update_ms"] = update_ms / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DStarRepair)
    ->Args({0, 1, 1})->Args({1, 1, 1})->Args({2, 1, 1})->Args({1, 0, 1})
    ->Args({0, 1, 0})->Args({1, 1, 0})->Args({2, 1, 0})->Args({1, 0, 0})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

void BM_AStarFromScratch(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  s.applyScan();
  AStarPlanner as(asConfig());
  Path p;
  for (auto _ : state) {
    if (!as.plan(s.tree, s.moved, s.goal, p)) throw std::runtime_error(as.lastStats().reason);
  }
  state.counters["expanded"] = static_cast<double>(as.lastStats().expanded);
  state.counters["path_cost"] = p.cost;
  s.revertScan();
}
BENCHMARK(BM_AStarFromScratch)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_AStarSearchOnly(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  s.applyScan();
  CostMap costs(asConfig().cost);
  costs.build(s.tree);
  AStarPlanner as(asConfig());
  Path p;
  for (auto _ : state) {
    if (!as.plan(costs, s.moved, s.goal, p)) throw std::runtime_error(as.lastStats().reason);
  }
  state.counters["expanded"] = static_cast<double>(as.lastStats().expanded);
  state.counters["path_cost"] = p.cost;
  s.revertScan();
}
BENCHMARK(BM_AStarSearchOnly)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_DStarInitialPlan(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  Path p;
  std::size_t expanded = 0, nodes = 0;
  for (auto _ : state) {
    DStarPlus ds(dsConfig());
    if (!ds.plan(s.tree, s.start, s.goal, p)) throw std::runtime_error(ds.lastStats().reason);
    expanded = ds.lastStats().expanded;
    nodes = ds.nodeCount();
  }
  state.counters["expanded"] = static_cast<double>(expanded);
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["waypoints"] = static_cast<double>(p.waypoints_W.size());
}
BENCHMARK(BM_DStarInitialPlan)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(5);

// A fresh D*+ search on the changed map (cost layer already held): what the
// repair replaces when the same backward search is redone from scratch.
void BM_DStarFreshSearch(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  s.applyScan();
  DStarPlus ds(dsConfig());
  Path p;
  if (!ds.plan(s.tree, s.moved, s.goal, p)) throw std::runtime_error(ds.lastStats().reason);
  for (auto _ : state) {
    if (!ds.plan(s.tree, s.moved, s.goal, p)) throw std::runtime_error(ds.lastStats().reason);
  }
  state.counters["expanded"] = static_cast<double>(ds.lastStats().expanded);
  state.counters["path_cost"] = p.cost;
  s.revertScan();
}
BENCHMARK(BM_DStarFreshSearch)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(10);

// The explorer's usual call: a new goal on the map the planner already holds
// (the cost layer is kept; only the search is new).
void BM_DStarNewGoal(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  DStarPlus ds(dsConfig());
  Path p;
  if (!ds.plan(s.tree, s.start, s.goal, p)) throw std::runtime_error(ds.lastStats().reason);
  const Vector3d goals[2] = {Vector3d(40.0, centreY(40.0), 0.0), s.goal};
  int i = 0;
  for (auto _ : state) {
    if (!ds.plan(s.tree, s.start, goals[i++ % 2], p))
      throw std::runtime_error(ds.lastStats().reason);
  }
  state.counters["expanded"] = static_cast<double>(ds.lastStats().expanded);
}
BENCHMARK(BM_DStarNewGoal)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_CostLayerBuild(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  CostMap costs(dsConfig().cost);
  for (auto _ : state) costs.build(s.tree);
  state.counters["occupied_cells"] = static_cast<double>(costs.occupiedCount());
  state.counters["layer_cells"] = static_cast<double>(costs.layerCells());
}
BENCHMARK(BM_CostLayerBuild)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(5);

// Planning-resolution choice: cost-layer build and A* search (x = 10 -> 55 m)
// at 0.2 / 0.4 / 0.8 m with a ~2 m risk range. Argument: resolution in mm.
void BM_Resolution(benchmark::State& state) {
  Scene& s = scene(0);
  AStarPlanner::Config c;
  c.cost.resolution_m = static_cast<double>(state.range(0)) * 1e-3;
  c.cost.risk_radius_vox = state.range(0) == 200 ? 10 : state.range(0) == 400 ? 5 : 3;
  double build_ms = 0.0, search_ms = 0.0;
  Path p;
  AStarPlanner as(c);
  for (auto _ : state) {
    CostMap m(c.cost);
    const double t0 = cpuSeconds();
    m.build(s.tree);
    const double t1 = cpuSeconds();
    if (!as.plan(m, s.start, s.goal, p)) throw std::runtime_error(as.lastStats().reason);
    const double t2 = cpuSeconds();
    build_ms += 1e3 * (t1 - t0);
    search_ms += 1e3 * (t2 - t1);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["build_ms"] = build_ms / n;
  state.counters["search_ms"] = search_ms / n;
  state.counters["expanded"] = static_cast<double>(as.lastStats().expanded);
  state.counters["path_cost"] = p.cost;
}
BENCHMARK(BM_Resolution)->Arg(200)->Arg(400)->Arg(800)->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
