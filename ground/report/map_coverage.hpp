#pragma once
// Coverage of a flight map against the simulator's truth (mcq_sim
// --export-truth, docs/world.md): the share of the truth's cells that the map
// knows (free or occupied), cell by cell at the same resolution. Explored
// volume is what the map knows; coverage is that against the truth.
//
// Over time: the flight's map snapshots (<flight log dir>/map_snapshots/
// map_<5-digit mission seconds>.bt, mcq_flight --map-snapshot-every-s), each
// compared with the same truth; without snapshots, the final map alone.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace mcq::ground {

struct CoverageOptions {
  bool count_free = true;      // truth free cells (the cave's air)
  bool count_occupied = true;  // truth occupied cells (the wall shell)
  // Truth cells whose centre is above this height are left out (e.g. a
  // skylight shaft that is not part of the tubes); +inf: none.
  double z_max_m = std::numeric_limits<double>::infinity();
};

// The truth cells to be known, loaded once and compared with many maps.
class TruthCells {
 public:
  // Throws std::runtime_error naming the file if it is missing, not an
  // OctoMap .bt, or has no cell of the classes asked for.
  static TruthCells load(const std::string& truth_bt, const CoverageOptions& options = {});

  double resolution_m() const { return resolution_m_; }
  std::size_t size() const { return keys_.size(); }
  std::size_t free_cells() const { return free_; }
  std::size_t occupied_cells() const { return occupied_; }
  const std::string& path() const { return path_; }

  // How many of the truth cells the map knows (any state). Throws
  // std::runtime_error naming both files if the map is unreadable or its
  // resolution is not the truth's.
  std::size_t knownIn(const std::string& map_bt) const;

  // Where the coverage is missing: every truth cell the map does not know,
  // with its column's extent (the lowest and highest truth cell of the same
  // x, y), so that a gap can be told floor from ceiling from mid-air. In key
  // order. Same errors as knownIn.
  struct Unknown {
    double x_m = 0.0, y_m = 0.0, z_m = 0.0;  // cell centre
    bool occupied = false;                   // the truth's class
    double column_min_z_m = 0.0, column_max_z_m = 0.0;
  };
  std::vector<Unknown> unknownIn(const std::string& map_bt) const;

 private:
  std::string path_;
  double resolution_m_ = 0.0;
  // OcTreeKey packed as 3 x 16 bits (x major), shifted left by one, the
  // lowest bit the truth's class (1 occupied): sorted, a column is one run.
  std::vector<std::uint64_t> keys_;
  std::size_t free_ = 0, occupied_ = 0;
};

struct MapSnapshot {
  double t_s = 0.0;  // mission seconds from the file name
  std::string path;
};

// map_<digits>.bt files of DIR sorted by time; other files are ignored. A
// missing folder gives an empty list.
std::vector<MapSnapshot> listMapSnapshots(const std::string& dir);

struct CoverageRow {
  double t_s = 0.0;
  std::size_t known_truth_cells = 0;
  double coverage_fraction = 0.0;
};

struct RunCoverage {
  std::string truth_bt;
  double resolution_m = 0.0;
  std::size_t truth_cells = 0, truth_free_cells = 0, truth_occupied_cells = 0;
  std::vector<CoverageRow> rows;  // in time order
  bool from_snapshots = false;    // false: the final map alone
  std::string final_map;          // the final map compared (may be "")
  std::vector<std::string> notes;
  // First time the coverage reached the fraction (to the snapshot period:
  // the first snapshot at or above it, or the final map), nullopt if never,
  // and nullopt without snapshots (the final map alone does not say when).
  std::optional<double> timeTo(double fraction) const;
  double finalFraction() const { return rows.empty() ? 0.0 : rows.back().coverage_fraction; }
};

// A run directory (mcq_scenario's): its flight/map_snapshots/ if any, and the
// final map (flight/map.bt, else the ground's map.bt) at the mission's end
// (flight/summary.txt mission_time_s, else the last snapshot's time). Throws
// std::runtime_error naming what is missing.
RunCoverage computeRunCoverage(const std::string& run_dir, const TruthCells& truth);

// coverage.csv (t_s,known_truth_cells,coverage_fraction) and
// coverage_summary.txt ("key: value": truth cells, final fraction, time to
// 90/95/99 %) into out_dir (created). Throws std::runtime_error on a write error.
void writeRunCoverage(const RunCoverage& c, const std::string& out_dir);

// TruthCells::unknownIn's cells as CSV (x_m,y_m,z_m,occupied,column_min_z_m,
// column_max_z_m); throws std::runtime_error on a write error.
void writeUnknownCells(const std::vector<TruthCells::Unknown>& cells, const std::string& csv_path);

}  // namespace mcq::ground
