// One VLP-16-like scan (28,800 points) in a 5 m diameter tube at 0.2 m:
// Mapper::insertScan against plain OcTree::insertPointCloud, at 30 m and 100 m range.
#include <benchmark/benchmark.h>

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

void BM_InsertScanFast(benchmark::State& state) {
  const double range = static_cast<double>(state.range(0));
  Mapper::Config cfg;
  cfg.max_range_m = range;
  mcq::mapping::InsertStats st;
  for (auto _ : state) {
    state.PauseTiming();
    Mapper m(cfg);
    state.ResumeTiming();
    st = m.insertScan(scan(), kOrigin);
    benchmark::DoNotOptimize(st);
  }
  state.counters["rays"] = static_cast<double>(st.end_voxels + st.maxrange_rays);
  state.counters["free_cells"] = static_cast<double>(st.free_cells);
  state.counters["known_cells"] = static_cast<double>(st.cells_created);
  state.counters["ray_cells"] = static_cast<double>(st.ray_cells_visited);
  // Agreement with the plain call on the same scan.
  Mapper m(cfg);
  m.insertScan(scan(), kOrigin);
  octomap::OcTree plain(cfg.resolution_m);
  plain.insertPointCloud(toOctomap(scan()), octomap::point3d(0.f, 0.f, 0.15f), range);
  state.counters["agreement"] = mt::compareTrees(m.tree(), plain).fraction();
}

void BM_InsertScanFastSteady(benchmark::State& state) {
  // Second and later scans into an existing map (the steady state in flight).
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

void BM_InsertPointCloudPlain(benchmark::State& state) {
  const double range = static_cast<double>(state.range(0));
  const octomap::Pointcloud pc = toOctomap(scan());
  for (auto _ : state) {
    state.PauseTiming();
    octomap::OcTree tree(0.2);
    state.ResumeTiming();
    tree.insertPointCloud(pc, octomap::point3d(0.f, 0.f, 0.15f), range);
    benchmark::DoNotOptimize(tree.size());
  }
}

}  // namespace

void BM_InsertPointCloudPlainSteady(benchmark::State& state) {
  const double range = static_cast<double>(state.range(0));
  const octomap::Pointcloud pc = toOctomap(scan());
  octomap::OcTree tree(0.2);
  tree.insertPointCloud(pc, octomap::point3d(0.f, 0.f, 0.15f), range);
  for (auto _ : state) {
    tree.insertPointCloud(pc, octomap::point3d(0.f, 0.f, 0.15f), range);
    benchmark::DoNotOptimize(tree.size());
  }
}

BENCHMARK(BM_InsertScanFast)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_InsertScanFastSteady)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InsertPointCloudPlain)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_InsertPointCloudPlainSteady)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_MAIN();
