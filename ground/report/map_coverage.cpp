#include "report/map_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <stdexcept>

#include <octomap/OcTree.h>

namespace mcq::ground {

namespace fs = std::filesystem;

namespace {

std::uint64_t pack(const octomap::OcTreeKey& k) {
  return (static_cast<std::uint64_t>(k[0]) << 32) | (static_cast<std::uint64_t>(k[1]) << 16) |
         static_cast<std::uint64_t>(k[2]);
}

octomap::OcTreeKey unpack(std::uint64_t v) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>((v >> 32) & 0xffff),
                            static_cast<octomap::key_type>((v >> 16) & 0xffff),
                            static_cast<octomap::key_type>(v & 0xffff));
}

std::unique_ptr<octomap::OcTree> readTree(const std::string& path, const char* role) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(std::string(role) + " " + path + ": no such file");
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  if (!tree->readBinary(path))
    throw std::runtime_error(std::string(role) + " " + path + ": not an OctoMap binary tree (.bt)");
  return tree;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

}  // namespace

TruthCells TruthCells::load(const std::string& truth_bt, const CoverageOptions& o) {
  const auto truth = readTree(truth_bt, "truth");
  TruthCells t;
  t.path_ = truth_bt;
  t.resolution_m_ = truth->getResolution();
  const unsigned max_depth = truth->getTreeDepth();
  for (auto it = truth->begin_leafs(); it != truth->end_leafs(); ++it) {
    const bool occ = truth->isNodeOccupied(*it);
    if (occ ? !o.count_occupied : !o.count_free) continue;
    // A pruned leaf at depth d stands for 2^(16-d) cells a side: count each.
    const unsigned n = 1u << (max_depth - it.getDepth());
    const octomap::OcTreeKey base = it.getIndexKey();  // the leaf's lowest corner cell
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j)
        for (unsigned k = 0; k < n; ++k) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(base[0] + i),
                                       static_cast<octomap::key_type>(base[1] + j),
                                       static_cast<octomap::key_type>(base[2] + k));
          if (std::isfinite(o.z_max_m) && truth->keyToCoord(key[2]) > o.z_max_m) continue;
          t.keys_.push_back(pack(key) << 1 | (occ ? 1u : 0u));
          ++(occ ? t.occupied_ : t.free_);
        }
  }
  if (t.keys_.empty())
    throw std::runtime_error("truth " + truth_bt + ": no cell of the counted classes" +
                             (std::isfinite(o.z_max_m) ? " below z " + fmt(o.z_max_m) + " m" : std::string()));
  std::sort(t.keys_.begin(), t.keys_.end());  // neighbouring cells: neighbouring tree paths
  return t;
}

namespace {
std::unique_ptr<octomap::OcTree> readMapAt(const std::string& map_bt, double resolution_m, const std::string& truth) {
  auto map = readTree(map_bt, "map");
  if (std::abs(map->getResolution() - resolution_m) > 1e-9)
    throw std::runtime_error("map " + map_bt + " has resolution " + fmt(map->getResolution()) + " m, truth " + truth +
                             " has " + fmt(resolution_m) + " m: export the truth at the map's resolution "
                             "(mcq_sim --export-truth FILE --resolution R)");
  return map;
}
}  // namespace

std::size_t TruthCells::knownIn(const std::string& map_bt) const {
  const auto map = readMapAt(map_bt, resolution_m_, path_);
  std::size_t known = 0;
  for (const auto v : keys_)
    if (map->search(unpack(v >> 1)) != nullptr) ++known;
  return known;
}

std::vector<TruthCells::Unknown> TruthCells::unknownIn(const std::string& map_bt) const {
  const auto map = readMapAt(map_bt, resolution_m_, path_);
  std::vector<Unknown> out;
  const auto column = [](std::uint64_t v) { return v >> 17; };  // x, y of a packed key
  for (std::size_t b = 0; b < keys_.size();) {
    std::size_t e = b + 1;
    while (e < keys_.size() && column(keys_[e]) == column(keys_[b])) ++e;
    // Sorted: the column's first and last entries are its lowest and highest cells.
    const double z_lo = map->keyToCoord(unpack(keys_[b] >> 1)[2]);
    const double z_hi = map->keyToCoord(unpack(keys_[e - 1] >> 1)[2]);
    for (std::size_t i = b; i < e; ++i) {
      const octomap::OcTreeKey k = unpack(keys_[i] >> 1);
      if (map->search(k) != nullptr) continue;
      const octomap::point3d c = map->keyToCoord(k);
      out.push_back({c.x(), c.y(), c.z(), (keys_[i] & 1u) != 0, z_lo, z_hi});
    }
    b = e;
  }
  return out;
}

void writeUnknownCells(const std::vector<TruthCells::Unknown>& cells, const std::string& csv_path) {
  std::ofstream f(csv_path);
  if (!f) throw std::runtime_error("cannot write " + csv_path);
  f << "x_m,y_m,z_m,occupied,column_min_z_m,column_max_z_m\n";
  for (const auto& c : cells)
    f << fmt(c.x_m) << ',' << fmt(c.y_m) << ',' << fmt(c.z_m) << ',' << (c.occupied ? 1 : 0) << ','
      << fmt(c.column_min_z_m) << ',' << fmt(c.column_max_z_m) << '\n';
  if (!f) throw std::runtime_error("cannot write " + csv_path);
}

std::vector<MapSnapshot> listMapSnapshots(const std::string& dir) {
  std::vector<MapSnapshot> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  static const std::regex name(R"(map_([0-9]+)\.bt)");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string f = e.path().filename().string();
    if (!e.is_regular_file() || !std::regex_match(f, m, name)) continue;
    out.push_back({std::stod(m[1].str()), e.path().string()});
  }
  std::sort(out.begin(), out.end(), [](const MapSnapshot& a, const MapSnapshot& b) { return a.t_s < b.t_s; });
  return out;
}

std::optional<double> RunCoverage::timeTo(double fraction) const {
  // The final map alone says the share was reached by the end, not when.
  if (!from_snapshots) return std::nullopt;
  for (const auto& r : rows)
    if (r.coverage_fraction >= fraction) return r.t_s;
  return std::nullopt;
}

namespace {

std::optional<double> summaryNumber(const fs::path& summary, const std::string& key) {
  std::ifstream f(summary);
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key + ": ", 0) == 0) {
      try {
        const double v = std::stod(line.substr(key.size() + 2));
        if (std::isfinite(v)) return v;
      } catch (const std::exception&) {
      }
    }
  return std::nullopt;
}

}  // namespace

RunCoverage computeRunCoverage(const std::string& run_dir, const TruthCells& truth) {
  if (!fs::is_directory(run_dir)) throw std::runtime_error("run " + run_dir + ": no such directory");
  RunCoverage c;
  c.truth_bt = truth.path();
  c.resolution_m = truth.resolution_m();
  c.truth_cells = truth.size();
  c.truth_free_cells = truth.free_cells();
  c.truth_occupied_cells = truth.occupied_cells();
  const fs::path run(run_dir);
  const auto snaps = listMapSnapshots((run / "flight" / "map_snapshots").string());
  auto row = [&](double t, const std::string& map) {
    const std::size_t k = truth.knownIn(map);
    c.rows.push_back({t, k, static_cast<double>(k) / static_cast<double>(truth.size())});
  };
  for (const auto& s : snaps) row(s.t_s, s.path);
  c.from_snapshots = !snaps.empty();
  for (const auto& candidate : {run / "flight" / "map.bt", run / "map.bt"})
    if (fs::is_regular_file(candidate)) {
      c.final_map = candidate.string();
      break;
    }
  const auto end_s = summaryNumber(run / "flight" / "summary.txt", "mission_time_s");
  if (!c.final_map.empty()) {
    double t = end_s ? *end_s : (snaps.empty() ? std::nan("") : snaps.back().t_s);
    if (!std::isfinite(t)) {
      c.notes.push_back("no mission time in flight/summary.txt: the final map is at t = 0");
      t = 0.0;
    }
    // The final map is the last word; a snapshot at the same time or later
    // (the mission ended on a snapshot) is replaced by it.
    while (!c.rows.empty() && c.rows.back().t_s >= t) c.rows.pop_back();
    row(t, c.final_map);
  } else if (snaps.empty()) {
    throw std::runtime_error("run " + run_dir + ": no map (neither flight/map_snapshots/map_*.bt nor flight/map.bt "
                             "nor map.bt)");
  } else {
    c.notes.push_back("no final map: coverage ends at the last snapshot");
  }
  if (!c.from_snapshots)
    c.notes.push_back("no map snapshots (flight/map_snapshots/): coverage from the final map only");
  return c;
}

void writeRunCoverage(const RunCoverage& c, const std::string& out_dir) {
  fs::create_directories(out_dir);
  const fs::path csv = fs::path(out_dir) / "coverage.csv";
  {
    std::ofstream f(csv);
    if (!f) throw std::runtime_error("cannot write " + csv.string());
    f << "t_s,known_truth_cells,coverage_fraction\n";
    for (const auto& r : c.rows) f << fmt(r.t_s) << ',' << r.known_truth_cells << ',' << fmt(r.coverage_fraction) << '\n';
    if (!f) throw std::runtime_error("cannot write " + csv.string());
  }
  const fs::path txt = fs::path(out_dir) / "coverage_summary.txt";
  std::ofstream f(txt);
  if (!f) throw std::runtime_error("cannot write " + txt.string());
  auto opt = [](const std::optional<double>& v) { return v ? fmt(*v) : std::string("nan"); };
  f << "truth: " << c.truth_bt << "\n"
    << "resolution_m: " << fmt(c.resolution_m) << "\n"
    << "truth_cells: " << c.truth_cells << "\n"
    << "truth_free_cells: " << c.truth_free_cells << "\n"
    << "truth_occupied_cells: " << c.truth_occupied_cells << "\n"
    << "source: " << (c.from_snapshots ? "snapshots" : "final map") << "\n"
    << "final_map: " << (c.final_map.empty() ? "(none)" : c.final_map) << "\n"
    << "samples: " << c.rows.size() << "\n"
    << "final_t_s: " << (c.rows.empty() ? "nan" : fmt(c.rows.back().t_s)) << "\n"
    << "final_known_truth_cells: " << (c.rows.empty() ? 0 : c.rows.back().known_truth_cells) << "\n"
    << "final_coverage_fraction: " << fmt(c.finalFraction()) << "\n"
    << "time_to_90_s: " << opt(c.timeTo(0.90)) << "\n"
    << "time_to_95_s: " << opt(c.timeTo(0.95)) << "\n"
    << "time_to_99_s: " << opt(c.timeTo(0.99)) << "\n";
  for (const auto& n : c.notes) f << "note: " << n << "\n";
}

}  // namespace mcq::ground
