// Frontier update (Explorer::update: Alg. 1 on the changed cells, store, clusters,
// D/I classification and selection) after one scan, in maps of 1e5, 1e6 and 1e7
// known cells. The map is a straight 5 m radius tube along x, prebuilt for
// x in [-L, 0] (walls occupied, inside free). The change set of each timed update
// is the one flight produces: the next Mapper::insertScan of a vehicle flying
// along the tube at 1 m/s (a VLP-16 scan every 0.1 m, flight's 0.2 m cells and
// 30 m range) with a gentle weave and fresh range noise every scan, into the map
// of its previous scans (the flight case of bench_mapping). The update cost
// should depend on those changes, not on L. Second argument: the view-point
// clearance in cm (0: off; 130: the flight's, the D*+ vehicle radius of
// flight/app/flight_tuning.cpp; 100 and 120: earlier ones, kept for comparison).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <utility>
#include <memory>

#include "../flight/mapping/synthetic_tube_scan.hpp"
#include "explorer/explorer.hpp"
#include "mapping/mapper.hpp"

namespace {

using mcq::explorer::Explorer;
using mcq::mapping::Mapper;
namespace mt = mcq::mapping::testing;

constexpr double kRes = 0.2;
constexpr double kTubeRadius = 5.0;

// Free interior and occupied wall ring of the tube, slice by slice.
void buildTube(Mapper& m, std::size_t target_cells) {
  const int r_cells = static_cast<int>(std::ceil(kTubeRadius / kRes));
  std::vector<octomap::OcTreeKey> free, occ;
  std::size_t known = 0;
  for (int ix = -1; known < target_cells; --ix) {
    for (int iy = -r_cells - 1; iy <= r_cells; ++iy)
      for (int iz = -r_cells - 1; iz <= r_cells; ++iz) {
        const double y = (iy + 0.5) * kRes, z = (iz + 0.5) * kRes;
        const double rho = std::hypot(y, z);
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(32768 + ix),
                                   static_cast<octomap::key_type>(32768 + iy),
                                   static_cast<octomap::key_type>(32768 + iz));
        if (rho < kTubeRadius - kRes) {
          free.push_back(k);
        } else if (rho < kTubeRadius + kRes) {
          occ.push_back(k);
        }
      }
    if (free.size() + occ.size() > 200000) {
      known += m.insertCells(free, occ).cells_created;
      free.clear();
      occ.clear();
    }
  }
  if (!free.empty() || !occ.empty()) m.insertCells(free, occ);
  m.resetChangeDetection();
}

// Scan i of the flight: 1 m/s along the axis from x = -3, 10 scans a second, a
// gentle lateral and vertical weave (as bench_mapping's flight case).
Eigen::Vector3d flightPose(int i) {
  const double x = -3.0 + 0.1 * i;
  return {x, 0.4 * std::sin(0.3 * x), 0.15 + 0.2 * std::sin(0.5 * x)};
}
mt::TubeScanConfig flightScanConfig(int i) {
  mt::TubeScanConfig c;
  c.seed = 100 + static_cast<std::uint64_t>(i);  // fresh range noise every scan
  return c;
}

struct Fixture {
  std::unique_ptr<Mapper> mapper;
  std::unique_ptr<Explorer> explorer;
  int scan = 0;
  // Inserts the next scan; returns the vehicle position, v_fwd (paper Eq. 2).
  Eigen::Vector3d next(Eigen::Vector3d& v_fwd) {
    const Eigen::Vector3d o = flightPose(scan);
    v_fwd = (o - flightPose(scan - 1)).normalized();
    mapper->insertScan(mt::tubeScan(o, flightScanConfig(scan)), o);
    ++scan;
    return o;
  }
};

Fixture& fixture(std::size_t cells, long clearance_cm) {
  static std::map<std::pair<std::size_t, long>, Fixture> cache;
  Fixture& f = cache[{cells, clearance_cm}];
  if (!f.mapper) {
    Mapper::Config mc;
    mc.max_range_m = 30.0;
    f.mapper = std::make_unique<Mapper>(mc);
    buildTube(*f.mapper, cells);
    mcq::explorer::ExplorerConfig ec;
    ec.view_point_clearance_m = 0.01 * static_cast<double>(clearance_cm);
    f.explorer = std::make_unique<Explorer>(ec);
    // First scans near the open end: their many new cells are processed untimed.
    for (int i = 0; i < 10; ++i) {
      Eigen::Vector3d v;
      const Eigen::Vector3d o = f.next(v);
      f.explorer->update(*f.mapper, o, v, 0.1 * i);
      f.mapper->resetChangeDetection();
    }
  }
  return f;
}

// The timed call alone, for callgrind --toggle-collect='*timedFrontierUpdate*'
// (the untimed first scans also run updateFrontiers, through Explorer::update).
__attribute__((noinline)) void timedFrontierUpdate(Explorer& e, const Mapper& m, const Eigen::Vector3d& p_W,
                                                   mcq::explorer::ExplorationResult& r) {
  e.updateFrontiers(m, p_W, r);
}

// Alg. 1 + store + clusters only (Explorer::updateFrontiers).
void BM_FrontierUpdateAfterScan(benchmark::State& state) {
  Fixture& f = fixture(static_cast<std::size_t>(state.range(0)), static_cast<long>(state.range(1)));
  std::size_t changed = 0, examined = 0, clusters = 0, n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Eigen::Vector3d v;
    const Eigen::Vector3d o = f.next(v);
    state.ResumeTiming();
    mcq::explorer::ExplorationResult r;
    timedFrontierUpdate(*f.explorer, *f.mapper, o, r);
    benchmark::DoNotOptimize(r);
    state.PauseTiming();
    f.explorer->classifyAndSelect(*f.mapper, o, v, r);
    f.mapper->resetChangeDetection();
    changed += r.changed_cells;
    examined += r.cells_examined;
    clusters += r.num_clusters;
    ++n;
    state.ResumeTiming();
  }
  state.counters["known_cells"] = static_cast<double>(f.mapper->knownCellCount());
  state.counters["changed_per_scan"] = static_cast<double>(changed) / static_cast<double>(n);
  state.counters["examined_per_scan"] = static_cast<double>(examined) / static_cast<double>(n);
  state.counters["clusters"] = static_cast<double>(clusters) / static_cast<double>(n);
}

// Alg. 2 + selection (Explorer::classifyAndSelect) on the same maps.
void BM_ClassifyAndSelect(benchmark::State& state) {
  Fixture& f = fixture(static_cast<std::size_t>(state.range(0)), static_cast<long>(state.range(1)));
  std::size_t direct = 0, indirect = 0, n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Eigen::Vector3d v;
    const Eigen::Vector3d o = f.next(v);
    mcq::explorer::ExplorationResult r;
    f.explorer->updateFrontiers(*f.mapper, o, r);
    f.mapper->resetChangeDetection();
    state.ResumeTiming();
    f.explorer->classifyAndSelect(*f.mapper, o, v, r);
    benchmark::DoNotOptimize(r);
    direct += r.num_direct;
    indirect += r.num_indirect;
    ++n;
  }
  state.counters["D"] = static_cast<double>(direct) / static_cast<double>(n);
  state.counters["I"] = static_cast<double>(indirect) / static_cast<double>(n);
}

// The whole Explorer::update (both halves), as the exploration step calls it.
void BM_ExplorerUpdate(benchmark::State& state) {
  Fixture& f = fixture(static_cast<std::size_t>(state.range(0)), static_cast<long>(state.range(1)));
  std::size_t changed = 0, n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Eigen::Vector3d v;
    const Eigen::Vector3d o = f.next(v);
    state.ResumeTiming();
    const auto r = f.explorer->update(*f.mapper, o, v, 0.1 * f.scan);
    benchmark::DoNotOptimize(r);
    state.PauseTiming();
    f.mapper->resetChangeDetection();
    changed += r.changed_cells;
    ++n;
    state.ResumeTiming();
  }
  state.counters["known_cells"] = static_cast<double>(f.mapper->knownCellCount());
  state.counters["changed_per_scan"] = static_cast<double>(changed) / static_cast<double>(n);
}

}  // namespace

BENCHMARK(BM_ExplorerUpdate)
    ->ArgsProduct({{100000, 1000000, 10000000}, {0, 100, 120, 130}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);
BENCHMARK(BM_ClassifyAndSelect)
    ->ArgsProduct({{100000, 1000000, 10000000}, {0, 100, 120, 130}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);
BENCHMARK(BM_FrontierUpdateAfterScan)
    ->ArgsProduct({{100000, 1000000, 10000000}, {0, 100, 120, 130}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);
BENCHMARK_MAIN();
