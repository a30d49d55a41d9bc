// One VLP-16-like scan (28,800 points) in a 5 m radius tube at 0.2 m:
// Mapper::insertScan against plain OcTree::insertPointCloud, at 30 m and 100 m range.
// Three cases: "Fast"/"Plain" = first scan into an empty map; "Steady" = the same
// scan again into that map; "Flight" = the next scan of a vehicle flying along the
// tube at 1 m/s (a scan every 0.1 m) into the map of its previous scans, which is
// what the flight stack sees.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

#include <sys/resource.h>

#include <octomap/OcTree.h>

#include "../flight/mapping/synthetic_tube_scan.hpp"
#include "../flight/mapping/tree_compare.hpp"
#include "mapping/mapper.hpp"

namespace {

using mcq::mapping::Mapper;
namespace mt = mcq::mapping::testing;

const Eigen::Vector3d kOrigin(0.0, 0.0, 0.15);

const std::vector<Eigen::Vector3f>& scan() {
  static const std::vector<Eigen::Vector3f> s = mt::tubeScan(kOrigin);
  return s;
}

octomap::Pointcloud toOctomap(const std::vector<Eigen::Vector3f>& pts) {
  octomap::Pointcloud pc;
  pc.reserve(pts.size());
  for (const auto& p : pts) pc.push_back(p.x(), p.y(), p.z());
  return pc;
}

octomap::point3d toPoint(const Eigen::Vector3d& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// Minor page faults of this thread so far: a scan that grows the tree into memory
// not yet touched pays them (~12 us each on this loaded VM), see docs/mapping.md.
double minorFaults() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_minflt);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Pose of scan i of the flight case: 1 m/s along the tube axis, 10 scans a second,
// a gentle lateral and vertical weave; scans 0..kFlightHistory-1 fill the map first.
constexpr int kFlightHistory = 10;
Eigen::Vector3d flightPose(int i) {
  const double x = -0.1 * kFlightHistory + 0.1 * i;
  return {x, 0.4 * std::sin(0.3 * x), 0.15 + 0.2 * std::sin(0.5 * x)};
}
mt::TubeScanConfig flightScanConfig(int i) {
  mt::TubeScanConfig c;
  c.seed = 100 + static_cast<std::uint64_t>(i);  // fresh range noise every scan
  return c;
}

void BM_InsertScanFast(benchmark::State& state) {
  // Arguments: range (m), reserve (1 = the default reserve_nodes, faulted in by the
  // untimed constructor; 0 = none: the scan allocates and faults in its memory).
  const double range = static_cast<double>(state.range(0));
  Mapper::Config cfg;
  cfg.max_range_m = range;
  if (state.range(1) == 0) cfg.reserve_nodes = 0;
  mcq::mapping::InsertStats st;
  double faults = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Mapper m(cfg);
    const double f0 = minorFaults();
    state.ResumeTiming();
    st = m.insertScan(scan(), kOrigin);
    benchmark::DoNotOptimize(st);
    state.PauseTiming();
    faults += minorFaults() - f0;
    state.ResumeTiming();
  }
  state.counters["page_faults"] =
      benchmark::Counter(faults, benchmark::Counter::kAvgIterations);
  state.counters["rays"] = static_cast<double>(st.end_voxels + st.maxrange_rays);
  state.counters["free_cells"] = static_cast<double>(st.free_cells);
  state.counters["known_cells"] = static_cast<double>(st.cells_created);
  state.counters["ray_cells"] = static_cast<double>(st.ray_cells_visited);
  // Agreement with the plain call on the same scan.
  Mapper m(cfg);
  m.insertScan(scan(), kOrigin);
  octomap::OcTree plain(cfg.resolution_m);
  plain.insertPointCloud(toOctomap(scan()), toPoint(kOrigin), range);
  state.counters["agreement"] = mt::compareTrees(m.tree(), plain).fraction();
}

void BM_InsertScanFastSteady(benchmark::State& state) {
  // The same scan again into the map it made.
  const double range = static_cast<double>(state.range(0));
  Mapper::Config cfg;
  cfg.max_range_m = range;
  Mapper m(cfg);
  m.insertScan(scan(), kOrigin);
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.insertScan(scan(), kOrigin));
    m.resetChangeDetection();
  }
}

void BM_InsertScanFastFlight(benchmark::State& state) {
  // Arguments: range (m), PCL voxel-grid leaf (cm, 0 = off).
  const double range = static_cast<double>(state.range(0));
  Mapper::Config cfg;
  cfg.max_range_m = range;
  cfg.voxel_filter_size_m = 0.01 * static_cast<double>(state.range(1));
  Mapper m(cfg);
  int i = 0;
  for (; i < kFlightHistory; ++i) {
    m.insertScan(mt::tubeScan(flightPose(i), flightScanConfig(i)), flightPose(i));
    m.resetChangeDetection();
  }
  double created = 0.0, faults = 0.0;
  std::int64_t n = 0;
  std::vector<double> scan_cpu_ms;  // per scan, for the median the issue asks for
  for (auto _ : state) {
    state.PauseTiming();
    const auto pts = mt::tubeScan(flightPose(i), flightScanConfig(i));
    state.ResumeTiming();
    const double f0 = minorFaults();
    const double t0 = threadCpuMs();
    const auto st = m.insertScan(pts, flightPose(i));
    scan_cpu_ms.push_back(threadCpuMs() - t0);
    faults += minorFaults() - f0;
    benchmark::DoNotOptimize(st);
    state.PauseTiming();
    m.resetChangeDetection();
    created += static_cast<double>(st.cells_created);
    ++n;
    ++i;
    state.ResumeTiming();
  }
  state.counters["new_cells"] = n ? created / static_cast<double>(n) : 0.0;
  state.counters["page_faults"] = n ? faults / static_cast<double>(n) : 0.0;
  state.counters["scan_median_cpu_ms"] = median(scan_cpu_ms);
  // Agreement with the plain call after the same sequence of scans.
  Mapper a(cfg);
  octomap::OcTree plain(cfg.resolution_m);
  for (int j = 0; j < kFlightHistory + 10; ++j) {
    const auto pts = mt::tubeScan(flightPose(j), flightScanConfig(j));
    a.insertScan(pts, flightPose(j));
    plain.insertPointCloud(toOctomap(pts), toPoint(flightPose(j)), range);
  }
  state.counters["agreement"] = mt::compareTrees(a.tree(), plain).fraction();
}

void BM_InsertPointCloudPlain(benchmark::State& state) {
  const double range = static_cast<double>(state.range(0));
  const octomap::Pointcloud pc = toOctomap(scan());
  for (auto _ : state) {
    state.PauseTiming();
    octomap::OcTree tree(0.2);
    state.ResumeTiming();
    tree.insertPointCloud(pc, toPoint(kOrigin), range);
    benchmark::DoNotOptimize(tree.size());
  }
}

void BM_InsertPointCloudPlainSteady(benchmark::State& state) {
  const double range = static_cast<double>(state.range(0));
  const octomap::Pointcloud pc = toOctomap(scan());
  octomap::OcTree tree(0.2);
  tree.insertPointCloud(pc, toPoint(kOrigin), range);
  for (auto _ : state) {
    tree.insertPointCloud(pc, toPoint(kOrigin), range);
    benchmark::DoNotOptimize(tree.size());
  }
}

void BM_InsertPointCloudPlainFlight(benchmark::State& state) {
  const double range = static_cast<double>(state.range(0));
  octomap::OcTree tree(0.2);
  int i = 0;
  for (; i < kFlightHistory; ++i)
    tree.insertPointCloud(toOctomap(mt::tubeScan(flightPose(i), flightScanConfig(i))),
                          toPoint(flightPose(i)), range);
  for (auto _ : state) {
    state.PauseTiming();
    const auto pc = toOctomap(mt::tubeScan(flightPose(i), flightScanConfig(i)));
    state.ResumeTiming();
    tree.insertPointCloud(pc, toPoint(flightPose(i)), range);
    benchmark::DoNotOptimize(tree.size());
    ++i;
  }
}

}  // namespace

BENCHMARK(BM_InsertScanFast)->Args({30, 1})->Args({100, 1})->Args({30, 0})->Args({100, 0})
    ->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_InsertScanFastSteady)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InsertScanFastFlight)->Args({30, 0})->Args({100, 0})->Args({30, 20})->Args({30, 30})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK(BM_InsertPointCloudPlain)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_InsertPointCloudPlainSteady)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_InsertPointCloudPlainFlight)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_MAIN();
