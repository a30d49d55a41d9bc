// Coverage against the truth: cell by cell at one resolution, pruned truth
// leaves counted cell by cell, snapshots in time order, the final map last,
// the time to a fraction, and named errors for bad inputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <octomap/OcTree.h>

#include "report/map_coverage.hpp"

namespace mcq::ground {
namespace {

namespace fs = std::filesystem;

class MapCoverage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mcq_cov_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "run" / "flight" / "map_snapshots");
    // Truth: a 1.6 m cube of free cells (8^3 = 512 at 0.2 m, aligned to the
    // tree so that it prunes into one leaf) and one occupied row of 8 cells.
    octomap::OcTree truth(0.2);
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        for (int k = 0; k < 8; ++k) truth.updateNode(cell(i, j, k), false);
    for (int i = 0; i < 8; ++i) truth.updateNode(cell(i, 0, 8), true);
    truth.updateInnerOccupancy();
    truth.prune();
    ASSERT_LT(truth.getNumLeafNodes(), 512u + 8u) << "the free cube must be pruned for the test to mean anything";
    truth_bt = (dir / "truth.bt").string();
    ASSERT_TRUE(truth.writeBinary(truth_bt));
  }
  void TearDown() override { fs::remove_all(dir); }

  static octomap::point3d cell(int i, int j, int k) {
    return octomap::point3d(0.1f + 0.2f * static_cast<float>(i), 0.1f + 0.2f * static_cast<float>(j),
                            0.1f + 0.2f * static_cast<float>(k));
  }
  // A map knowing the first `layers` z layers of the cube (64 cells each),
  // plus (if `wall`) the occupied row, plus cells outside the truth.
  static void writeMap(const fs::path& p, int layers, bool wall, double res = 0.2) {
    octomap::OcTree m(res);
    for (int k = 0; k < layers; ++k)
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) m.updateNode(cell(i, j, k), (i + j) % 2 == 0);  // either state counts
    if (wall)
      for (int i = 0; i < 8; ++i) m.updateNode(cell(i, 0, 8), true);
    m.updateNode(octomap::point3d(-5.f, -5.f, -5.f), false);  // not in the truth: never counted
    ASSERT_TRUE(m.writeBinary(p.string()));
  }
  fs::path dir;
  std::string truth_bt;
};

TEST_F(MapCoverage, PrunedTruthCountsEveryCellAndClassesCanBeChosen) {
  const auto all = TruthCells::load(truth_bt);
  EXPECT_EQ(all.size(), 520u);
  EXPECT_EQ(all.free_cells(), 512u);
  EXPECT_EQ(all.occupied_cells(), 8u);
  EXPECT_DOUBLE_EQ(all.resolution_m(), 0.2);
  CoverageOptions free_only;
  free_only.count_occupied = false;
  EXPECT_EQ(TruthCells::load(truth_bt, free_only).size(), 512u);
  CoverageOptions low;
  low.z_max_m = 0.4;  // layers k = 0, 1 (centres 0.1, 0.3 m)
  EXPECT_EQ(TruthCells::load(truth_bt, low).size(), 2u * 64u);
}

TEST_F(MapCoverage, SnapshotsInTimeOrderThenTheFinalMap) {
  const fs::path snaps = dir / "run" / "flight" / "map_snapshots";
  writeMap(snaps / "map_00020.bt", 4, false);
  writeMap(snaps / "map_00010.bt", 2, false);
  writeMap(snaps / "map_00030.bt", 8, false);
  std::ofstream(snaps / "notes.txt") << "ignored\n";
  writeMap(dir / "run" / "flight" / "map.bt", 8, true);
  std::ofstream(dir / "run" / "flight" / "summary.txt") << "phase: landed\nmission_time_s: 41.5\n";
  const auto truth = TruthCells::load(truth_bt);
  const auto c = computeRunCoverage((dir / "run").string(), truth);
  ASSERT_EQ(c.rows.size(), 4u);
  EXPECT_TRUE(c.from_snapshots);
  const double t[] = {10, 20, 30, 41.5};
  const std::size_t known[] = {128, 256, 512, 520};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(c.rows[i].t_s, t[i]);
    EXPECT_EQ(c.rows[i].known_truth_cells, known[i]);
    EXPECT_DOUBLE_EQ(c.rows[i].coverage_fraction, static_cast<double>(known[i]) / 520.0);
  }
  EXPECT_DOUBLE_EQ(*c.timeTo(0.90), 30.0);  // 512 / 520 = 98.5 %
  EXPECT_DOUBLE_EQ(*c.timeTo(0.95), 30.0);
  EXPECT_DOUBLE_EQ(*c.timeTo(0.99), 41.5);
  EXPECT_FALSE(c.timeTo(1.01));

  writeRunCoverage(c, (dir / "out").string());
  std::ifstream csv(dir / "out" / "coverage.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t_s,known_truth_cells,coverage_fraction");
  std::getline(csv, line);
  EXPECT_EQ(line, "10,128,0.246153846");
  std::ifstream sum(dir / "out" / "coverage_summary.txt");
  const std::string text((std::istreambuf_iterator<char>(sum)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("time_to_99_s: 41.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("truth_cells: 520\n"), std::string::npos) << text;
}

TEST_F(MapCoverage, WithoutSnapshotsTheFinalMapAloneAndSaysSo) {
  writeMap(dir / "run" / "flight" / "map.bt", 4, true);
  std::ofstream(dir / "run" / "flight" / "summary.txt") << "mission_time_s: 12\n";
  const auto c = computeRunCoverage((dir / "run").string(), TruthCells::load(truth_bt));
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_FALSE(c.from_snapshots);
  EXPECT_DOUBLE_EQ(c.rows[0].t_s, 12.0);
  EXPECT_EQ(c.rows[0].known_truth_cells, 264u);
  ASSERT_FALSE(c.notes.empty());
  EXPECT_NE(c.notes.back().find("final map only"), std::string::npos);
  EXPECT_FALSE(c.timeTo(0.5)) << "the final map alone does not say when 50 % was reached";
}

TEST_F(MapCoverage, UnknownCellsAreTheOnesTheMapLacksWithTheirColumnsExtent) {
  // The map knows layers k = 0..5 of the cube and not the wall row: unknown
  // are the 2 x 64 free cells of k = 6, 7 and the 8 occupied cells at k = 8.
  writeMap(dir / "map.bt", 6, false);
  const auto truth = TruthCells::load(truth_bt);
  const auto unknown = truth.unknownIn((dir / "map.bt").string());
  ASSERT_EQ(unknown.size(), truth.size() - truth.knownIn((dir / "map.bt").string()));
  ASSERT_EQ(unknown.size(), 2u * 64u + 8u);
  std::size_t occupied = 0;
  for (const auto& c : unknown) {
    EXPECT_GT(c.z_m, 1.2) << "a known layer reported unknown";
    EXPECT_NEAR(c.column_min_z_m, 0.1, 1e-6);
    // The column under the wall row (j = 0) reaches k = 8, the others k = 7.
    EXPECT_NEAR(c.column_max_z_m, c.y_m < 0.2 ? 1.7 : 1.5, 1e-6) << c.x_m << " " << c.y_m;
    if (c.occupied) {
      ++occupied;
      EXPECT_NEAR(c.z_m, 1.7, 1e-6);
    }
  }
  EXPECT_EQ(occupied, 8u);
  writeUnknownCells(unknown, (dir / "unknown.csv").string());
  std::ifstream csv(dir / "unknown.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "x_m,y_m,z_m,occupied,column_min_z_m,column_max_z_m");
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, unknown.size());
}

TEST_F(MapCoverage, BadInputsAreNamed) {
  const auto truth = TruthCells::load(truth_bt);
  try {
    computeRunCoverage((dir / "run").string(), truth);
    FAIL() << "a run without a map was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no map"), std::string::npos) << e.what();
  }
  writeMap(dir / "coarse.bt", 2, false, 0.4);
  try {
    truth.knownIn((dir / "coarse.bt").string());
    FAIL() << "a map of another resolution was compared";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("resolution 0.4"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "junk.bt") << "not a tree\n";
  EXPECT_THROW(TruthCells::load((dir / "junk.bt").string()), std::runtime_error);
  EXPECT_THROW(TruthCells::load((dir / "none.bt").string()), std::runtime_error);
  EXPECT_THROW(computeRunCoverage((dir / "nowhere").string(), truth), std::runtime_error);
}

}  // namespace
}  // namespace mcq::ground
