// The D*+ cost layer's share of a flight exploration step: what the
// exploration pipeline does with the changed cells of every scan
// (flight/autonomy/exploration_pipeline.cpp, run()):
//   CostMap::update(changed keys)      occupancy, risk/clearance layer, cost cache
//   goal planner costsChanged(cells)   D* Lite vertex updates of the goal search
//   home planner costsChanged(cells)   the same for the search rooted at home
// on one shared layer. The scans are flight's: a VLP-16 scan every 0.1 m of a
// vehicle flying along a 5 m radius tube at 1 m/s with a gentle weave, fresh
// range noise every scan, 0.2 m map, 30 m range, inserted by the flight
// Mapper (the flight case of bench_mapping / bench_frontiers). Between timed
// steps (untimed, as in flight): the goal planner repairs its path every scan
// and searches to a new goal 8 m ahead every 20 scans; the home planner
// repairs every 10 scans (home_path_every_scans).
//   BM_CostLayerStep   thread CPU time of the three calls per scan (manual
//                      time); counters: the parts, the median over scans,
//                      planning cells whose cost changed per scan.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <vector>

#include "../flight/mapping/synthetic_tube_scan.hpp"
#include "mapping/mapper.hpp"
#include "planner/dstar_plus.hpp"

namespace {

using mcq::mapping::Mapper;
using mcq::planner::CellIndex;
using mcq::planner::CostMap;
using mcq::planner::DStarPlus;
using mcq::planner::Path;
namespace mt = mcq::mapping::testing;

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Eigen::Vector3d flightPose(int i) {
  const double x = -50.0 + 0.1 * i;
  return {x, 0.4 * std::sin(0.3 * x), 0.15 + 0.2 * std::sin(0.5 * x)};
}

struct Flight {
  Mapper mapper{[] {
    Mapper::Config c;
    c.max_range_m = 30.0;
    return c;
  }()};
  std::shared_ptr<CostMap> layer;
  std::unique_ptr<DStarPlus> goal, home;
  std::vector<octomap::OcTreeKey> keys;
  std::vector<CellIndex> cells;
  int scan = 0;

  static DStarPlus::Config config() {
    DStarPlus::Config c;
    c.max_expansions = 150000;  // flight/app/main.cpp
    return c;
  }
  void insertNext() {
    mt::TubeScanConfig sc;
    sc.seed = 100 + static_cast<std::uint64_t>(scan);
    const Eigen::Vector3d o = flightPose(scan);
    mapper.insertScan(mt::tubeScan(o, sc), o);
    keys.clear();
    for (const auto& c : mapper.changedCells()) keys.push_back(c.key);
    ++scan;
  }
  void planGoal() {
    Path p;
    if (!goal->plan(mapper.tree(), flightPose(scan), flightPose(scan + 80), p))
      throw std::runtime_error("goal search: " + goal->lastStats().reason);
  }
  Flight() {
    for (int i = 0; i < 20; ++i) {  // the first scans make the map: not timed
      insertNext();
      mapper.resetChangeDetection();
    }
    layer = std::make_shared<CostMap>(config().cost);
    goal = std::make_unique<DStarPlus>(config(), layer);
    home = std::make_unique<DStarPlus>(config(), layer);
    planGoal();
    Path p;
    if (!home->plan(mapper.tree(), flightPose(scan), flightPose(0), p))
      throw std::runtime_error("home search: " + home->lastStats().reason);
  }
};

void BM_CostLayerStep(benchmark::State& state) {
  Flight f;
  double update_s = 0.0, goal_s = 0.0, home_s = 0.0;
  std::size_t changed_keys = 0, changed_cells = 0;
  std::vector<double> steps;
  for (auto _ : state) {
    f.insertNext();  // untimed: the mapper's part of the step
    f.cells.clear();
    const double t0 = cpuSeconds();
    f.layer->update(f.keys, f.cells);
    const double t1 = cpuSeconds();
    f.goal->costsChanged(f.cells);
    const double t2 = cpuSeconds();
    f.home->costsChanged(f.cells);
    const double t3 = cpuSeconds();
    state.SetIterationTime(t3 - t0);
    steps.push_back(t3 - t0);
    update_s += t1 - t0;
    goal_s += t2 - t1;
    home_s += t3 - t2;
    changed_keys += f.keys.size();
    changed_cells += f.cells.size();
    // Untimed: the rest of the step keeps both searches as in flight.
    f.mapper.resetChangeDetection();
    Path p;
    if (f.scan % 20 == 0) {
      f.planGoal();
    } else if (!f.goal->replan(flightPose(f.scan), p)) {
      throw std::runtime_error("goal repair: " + f.goal->lastStats().reason);
    }
    if (f.scan % 10 == 0 && !f.home->replan(flightPose(f.scan), p))
      throw std::runtime_error("home repair: " + f.home->lastStats().reason);
  }
  const double n = static_cast<double>(state.iterations());
  std::sort(steps.begin(), steps.end());
  state.counters["median_ms"] = 1e3 * steps[steps.size() / 2];
  state.counters["update_ms"] = 1e3 * update_s / n;
  state.counters["goal_ms"] = 1e3 * goal_s / n;
  state.counters["home_ms"] = 1e3 * home_s / n;
  state.counters["keys"] = static_cast<double>(changed_keys) / n;
  state.counters["cells"] = static_cast<double>(changed_cells) / n;
  state.counters["home_nodes"] = static_cast<double>(f.home->nodeCount());
  state.counters["goal_nodes"] = static_cast<double>(f.goal->nodeCount());
}
BENCHMARK(BM_CostLayerStep)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(200);

}  // namespace

BENCHMARK_MAIN();
