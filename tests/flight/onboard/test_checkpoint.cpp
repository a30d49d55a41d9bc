// The flight's checkpoint (onboard/checkpoint.hpp): what is written is read
// back field for field; a missing, truncated or damaged checkpoint (or map)
// is refused with the file named; a write that does not finish never
// replaces the checkpoint before it; the map comes back with every known
// cell as it was (mapping::Mapper::restoreBinary).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "mapping/mapper.hpp"
#include "onboard/checkpoint.hpp"

namespace fs = std::filesystem;

namespace {

using mcq::onboard::Checkpoint;
using mcq::onboard::CheckpointError;
using mcq::onboard::CheckpointStore;

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A checkpoint with something other than the default in every part.
Checkpoint sample() {
  Checkpoint cp;
  cp.t_s = 123.455;
  cp.reason = "period";
  auto& ex = cp.stack.executive;
  auto& su = ex.supervisor;
  su.has_plan = true;
  su.plan.plan_id = "tube \"east\", v2";
  su.plan.version = 7;
  su.plan.time_budget_s = 321.5;
  su.plan.max_speed_m_s = 0.7;
  su.plan.exploration.strategy = "nearest_frontier";
  su.plan.exploration.stop_and_plan = true;
  su.plan.home_at_start = false;
  su.plan.home_W = {1.0 / 3.0, -2.5, 0.125};
  su.plan.geofence.enabled = true;
  su.plan.geofence.max_W = {40, 10, 5};
  su.plan.world = "worlds/straight.yaml";
  su.plan.trajectory.push_back({0.0, {0, 0, 0}, false, 0.0});
  su.plan.trajectory.push_back({4.0, {2, 0.5, 0}, true, 1.25});
  su.phase = mcq::mission::Phase::Reposition;
  su.failsafe_from = mcq::mission::Phase::Homing;
  su.mission_start_t_s = 10.005;
  su.mission_time_s = 113.45;
  su.last_transition_t_s = 120.0;
  su.last_reason = "dead end: global re-position\nsecond line";
  su.home_W = {3.0, 0.1, -2.7};
  su.no_frontier_since_t_s = 119.5;
  su.capacity_J = 5.1e5;
  ex.return_energy.power_sum = 201.25;
  ex.return_energy.power_weight = 0.99;
  ex.return_energy.has_power_t = true;
  ex.return_energy.power_t_s = 123.45;
  ex.battery = {123.4, 0.71, 1.5e5, 5.4e5, 210.0};
  ex.start_W = {3.0, 0.1, -2.7};
  ex.started = ex.airborne_seen = true;
  ex.hold_W = {20.0, 0.5, -1.2};
  ex.landed = false;
  ex.repositions = 2;
  ex.following = mcq::autonomy::GoalKind::Reposition;
  ex.last_energy_to_home_J = std::numeric_limits<double>::infinity();
  ex.trajectory_yaw_rad = {0.5, 1.25};
  ex.has_exploration = true;
  ex.exploration_kind = mcq::autonomy::GoalKind::Reposition;
  ex.exploration_goal_W = {25, 1, -1};
  ex.frontiers_direct = 3;
  ex.frontiers_indirect = 11;
  ex.explored_volume_m3 = 456.789;
  ex.home_path_length_m = 19.5;
  cp.stack.record = {80.5, 12.25, 4};
  cp.gate.last_sequence = {{"ground", 5}, {"operator with space", 12}};
  cp.gate.refused = 1;
  cp.onboard.control_gaps = 3;
  cp.onboard.rejected_by_kind = {{"imu:stamp goes backwards", 2}};
  cp.recorder = {180.0, true, 10.005, 4};
  cp.last_status_seq = 227;
  cp.last_event_seq = 31;
  return cp;
}

class CheckpointFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("mcq_checkpoint_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // A small map: a floor of occupied cells under a free box.
    std::vector<octomap::OcTreeKey> free_cells, occupied;
    const auto& t = mapper.tree();
    for (double x = 0; x < 2.0; x += 0.2)
      for (double y = 0; y < 2.0; y += 0.2) {
        occupied.push_back(t.coordToKey(x, y, 0.0));
        for (double z = 0.2; z < 1.0; z += 0.2) free_cells.push_back(t.coordToKey(x, y, z));
      }
    mapper.insertCells(free_cells, occupied);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::function<bool(const std::string&)> mapWriter() {
    return [this](const std::string& p) { return mapper.writeBinary(p); };
  }
  fs::path dir;
  mcq::mapping::Mapper mapper;
};

TEST_F(CheckpointFiles, WhatIsWrittenIsReadBackFieldForField) {
  CheckpointStore store(dir.string());
  store.write(sample(), mapWriter());
  const auto loaded = CheckpointStore(dir.string()).read();
  const Checkpoint want = sample(), &got = loaded.checkpoint;
  EXPECT_EQ(got.number, 1u);
  EXPECT_EQ(got.t_s, want.t_s);
  EXPECT_EQ(got.reason, want.reason);
  const auto &g = got.stack.executive, &w = want.stack.executive;
  EXPECT_TRUE(mcq::mission::samePlanContent(g.supervisor.plan, w.supervisor.plan)) << "exact doubles, quoted texts";
  EXPECT_EQ(g.supervisor.phase, w.supervisor.phase);
  EXPECT_EQ(g.supervisor.failsafe_from, w.supervisor.failsafe_from);
  EXPECT_EQ(g.supervisor.mission_start_t_s, w.supervisor.mission_start_t_s);
  EXPECT_EQ(g.supervisor.last_reason, w.supervisor.last_reason);
  EXPECT_EQ(g.supervisor.home_W, w.supervisor.home_W);
  EXPECT_EQ(g.supervisor.no_frontier_since_t_s, w.supervisor.no_frontier_since_t_s);
  EXPECT_EQ(g.supervisor.capacity_J, w.supervisor.capacity_J);
  EXPECT_EQ(g.return_energy.power_sum, w.return_energy.power_sum);
  EXPECT_EQ(g.return_energy.has_power_t, true);
  EXPECT_EQ(g.battery.soc, w.battery.soc);
  EXPECT_EQ(g.battery.capacity_J, w.battery.capacity_J);
  EXPECT_EQ(g.hold_W, w.hold_W);
  EXPECT_FALSE(g.landed);
  EXPECT_EQ(g.following, w.following);
  EXPECT_EQ(g.last_energy_to_home_J, w.last_energy_to_home_J) << "infinity survives";
  EXPECT_EQ(g.trajectory_yaw_rad, w.trajectory_yaw_rad);
  EXPECT_EQ(g.exploration_kind, w.exploration_kind);
  EXPECT_EQ(g.frontiers_indirect, 11u);
  EXPECT_EQ(g.home_path_length_m, w.home_path_length_m);
  EXPECT_EQ(got.stack.record.near_hover_time_s, 12.25);
  EXPECT_EQ(got.gate.last_sequence, want.gate.last_sequence);
  EXPECT_EQ(got.onboard.rejected_by_kind, want.onboard.rejected_by_kind);
  EXPECT_EQ(got.recorder.next_snapshot, 4);
  EXPECT_EQ(got.last_status_seq, 227u);
  EXPECT_EQ(got.last_event_seq, 31u);
  ASSERT_FALSE(loaded.map_path.empty());
  EXPECT_EQ(fs::path(loaded.map_path).filename(), "map-000001.bt");
}

TEST_F(CheckpointFiles, TheMapComesBackWithEveryKnownCellAsItWas) {
  CheckpointStore store(dir.string());
  store.write(sample(), mapWriter());
  const auto loaded = store.read();
  mcq::mapping::Mapper restored;
  EXPECT_EQ(restored.restoreBinary(loaded.map_path), mapper.knownCellCount());
  EXPECT_EQ(restored.knownVolume_m3(), mapper.knownVolume_m3());
  EXPECT_EQ(restored.changedCells().size(), mapper.knownCellCount()) << "newly known: the explorer sees them all";
  const auto& a = mapper.tree();
  const auto& b = restored.tree();
  std::size_t checked = 0;
  for (auto it = a.begin_leafs(); it != a.end_leafs(); ++it, ++checked) {
    const auto* n = b.search(it.getKey());
    ASSERT_NE(n, nullptr);
    EXPECT_EQ(b.isNodeOccupied(n), a.isNodeOccupied(*it));
    // At the clamping bound: a well-observed cell.
    EXPECT_NEAR(n->getOccupancy(), a.isNodeOccupied(*it) ? mapper.config().clamping_max : mapper.config().clamping_min,
                1e-3);
  }
  EXPECT_GT(checked, 100u);
  EXPECT_THROW(restored.restoreBinary(loaded.map_path), std::runtime_error) << "only into an empty map";
  mcq::mapping::MapperConfig coarse;
  coarse.resolution_m = 0.4;
  mcq::mapping::Mapper other(coarse);
  try {
    other.restoreBinary(loaded.map_path);
    FAIL() << "another resolution must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(loaded.map_path), std::string::npos) << e.what();
  }
}

TEST_F(CheckpointFiles, NoCheckpointIsAnErrorNamingThePath) {
  try {
    CheckpointStore(dir.string()).read();
    FAIL() << "expected CheckpointError";
  } catch (const CheckpointError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir / "checkpoint" / "checkpoint.txt").string()), std::string::npos) << what;
    EXPECT_NE(what.find("does not exist"), std::string::npos) << what;
  }
}

TEST_F(CheckpointFiles, ADamagedOrTruncatedCheckpointIsRefusedNamingTheFile) {
  CheckpointStore store(dir.string());
  store.write(sample(), mapWriter());
  const fs::path state = store.statePath();
  const std::string good = bytes(state);
  const auto refusal = [&](const std::string& text) {
    put(state, text);
    try {
      store.read();
    } catch (const CheckpointError& e) {
      return std::string(e.what());
    }
    return std::string("(read without an error)");
  };
  std::string flipped = good;
  flipped[good.find("supervisor.mission_time_s") + 27] ^= 1;  // one digit of the mission time
  std::string why = refusal(flipped);
  EXPECT_NE(why.find(state.string()), std::string::npos) << why;
  EXPECT_NE(why.find("damaged"), std::string::npos) << why;
  why = refusal(good.substr(0, good.size() / 2));
  EXPECT_NE(why.find(state.string()), std::string::npos) << why;
  EXPECT_NE(why.find("truncated"), std::string::npos) << why;
  why = refusal("");
  EXPECT_NE(why.find("empty"), std::string::npos) << why;
  // A consistent text of another kind: checksum right, content not a checkpoint.
  const std::string body = "something else 1\nnumber 1\n";
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(mcq::onboard::fnv1a64(body)));
  why = refusal(body + "checksum " + sum + "\n");
  EXPECT_NE(why.find("not a flight checkpoint"), std::string::npos) << why;
  // A missing key is named, with the file.
  std::string cut_key = good.substr(0, good.find("reason "));
  cut_key += good.substr(good.find('\n', good.find("reason ")) + 1);
  cut_key = cut_key.substr(0, cut_key.rfind("checksum "));
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(mcq::onboard::fnv1a64(cut_key)));
  why = refusal(cut_key + "checksum " + sum + "\n");
  EXPECT_NE(why.find("key 'reason' missing"), std::string::npos) << why;
  EXPECT_NE(why.find(state.string()), std::string::npos) << why;
  // Put back: readable again.
  put(state, good);
  EXPECT_NO_THROW(store.read());
}

TEST_F(CheckpointFiles, ADamagedOrMissingMapIsRefusedNamingIt) {
  CheckpointStore store(dir.string());
  store.write(sample(), mapWriter());
  const auto loaded = store.read();
  std::string map = bytes(loaded.map_path);
  map[map.size() / 2] ^= 0x40;
  put(loaded.map_path, map);
  try {
    store.read();
    FAIL() << "a damaged map must be refused";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(loaded.map_path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("damaged"), std::string::npos) << e.what();
  }
  fs::remove(loaded.map_path);
  try {
    store.read();
    FAIL() << "a missing map must be refused";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

// Atomicity: what a write leaves when it does not get to its end (a process
// killed while writing leaves the temporary files) is never read.
TEST_F(CheckpointFiles, AWriteThatDoesNotFinishNeverReplacesTheCheckpointBeforeIt) {
  CheckpointStore store(dir.string());
  Checkpoint first = sample();
  first.t_s = 50.0;
  store.write(first, mapWriter());
  const std::string state_before = bytes(store.statePath());
  const std::string map_before = bytes(store.read().map_path);

  // Killed while writing the state: a half-written temporary file.
  const std::string half = mcq::onboard::formatCheckpoint(sample());
  put(store.statePath() + ".tmp", half.substr(0, half.size() / 2));
  // Killed while writing the next map: a half-written map file.
  put((fs::path(store.dir()) / "map-000002.bt.tmp").string(), map_before.substr(0, map_before.size() / 2));
  auto loaded = store.read();
  EXPECT_EQ(loaded.checkpoint.t_s, 50.0);
  EXPECT_EQ(bytes(store.statePath()), state_before);
  EXPECT_EQ(bytes(loaded.map_path), map_before);

  // The map writer fails half-way: an error, and the first checkpoint stays.
  Checkpoint second = sample();
  second.t_s = 60.0;
  const auto failing = [&](const std::string& p) {
    put(p, map_before.substr(0, 10));
    return false;
  };
  EXPECT_THROW(store.write(second, failing), CheckpointError);
  loaded = store.read();
  EXPECT_EQ(loaded.checkpoint.t_s, 50.0);
  EXPECT_EQ(bytes(loaded.map_path), map_before);

  // The next write that finishes replaces it, and cleans up after the others.
  store.write(second, mapWriter());
  loaded = store.read();
  EXPECT_EQ(loaded.checkpoint.t_s, 60.0);
  EXPECT_EQ(loaded.checkpoint.number, 2u) << "the failed write used no number";
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(store.dir())) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  const std::vector<std::string> want{"checkpoint.txt", "map-000002.bt"};
  EXPECT_EQ(names, want) << "the first map and the temporary files are gone";
}

TEST_F(CheckpointFiles, ACheckpointWithoutAMapIsReadWithoutOne) {
  CheckpointStore store(dir.string());
  store.write(sample(), nullptr);
  const auto loaded = store.read();
  EXPECT_TRUE(loaded.map_path.empty());
  EXPECT_TRUE(loaded.checkpoint.map_file.empty());
}

TEST_F(CheckpointFiles, NumberingGoesOnAfterARestart) {
  CheckpointStore store(dir.string());
  store.write(sample(), mapWriter());
  store.write(sample(), mapWriter());
  CheckpointStore again(dir.string());
  again.continueAfter(again.read().checkpoint.number);
  again.write(sample(), mapWriter());
  EXPECT_EQ(again.read().checkpoint.number, 3u);
  EXPECT_EQ(fs::path(again.read().map_path).filename(), "map-000003.bt");
}

}  // namespace
