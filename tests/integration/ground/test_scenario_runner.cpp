// mcq_scenario's orchestration with stand-ins for mcq_sim and mcq_flight
// (shell scripts that record their arguments and wait for SIGTERM) and the
// real mcq_ground: no flight answers, so the run must end as "plan upload
// unanswered", stop its children, and still leave a complete run directory.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "app/process.hpp"
#include "plan/plan_yaml.hpp"
#include "test_domain.hpp"
#include "test_files.hpp"

namespace mcq::testing {
namespace {

namespace fs = std::filesystem;

void writeScript(const fs::path& p, const std::string& name) {
  std::ofstream(p) << "#!/bin/sh\n"
                      "echo \"$@\" > \"$(dirname \"$0\")/" << name << ".args\"\n"
                      "trap 'echo stopped >> \"$(dirname \"$0\")/" << name << ".args\"; exit 0' TERM\n"
                      "while :; do sleep 0.05; done\n";
  fs::permissions(p, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
}

TEST(ScenarioRunner, UnansweredUploadStillLeavesACompleteRunDir) {
  const fs::path dir = fs::temp_directory_path() / ("mcq_scenario_runner_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  writeScript(bin / "mcq_sim", "sim");
  writeScript(bin / "mcq_flight", "flight");
  fs::create_symlink(MCQ_GROUND_EXE, bin / "mcq_ground");

  std::ofstream(dir / "world.yaml") << "name: stand-in\n";
  // A trajectory from a CSV file beside the plan: the run records the plan
  // expanded too, since the copy of plan.yaml alone lacks legs.csv.
  std::ofstream(dir / "plan.yaml") << "plan_id: runner-test\nversion: 1\ntrajectory:\n  - csv: legs.csv\n";
  std::ofstream(dir / "legs.csv") << "t_s,x_m,y_m,z_m\n0,0,0,0\n10,2,0,0\n";
  std::ofstream(dir / "scenario.yaml") << "name: runner-test\nworld: world.yaml\nplan: plan.yaml\n"
                                          "seed: 7\nlockstep: false\nsim_time_limit_s: 50\n"
                                          "wall_time_limit_s: 60\n";
  const fs::path run = dir / "run";
  const std::string log = (dir / "scenario.log").string();
  ground::app::SpawnSpec spec{MCQ_SCENARIO_EXE,
                              {(dir / "scenario.yaml").string(), "--out", run.string(), "--bin-dir",
                               bin.string(), "--seed", "9", "--upload-timeout", "1", "--map-timeout", "1",
                               "--domain", std::to_string(testDomain())},
                              log,
                              {}};
  const int code = ground::app::runToEnd(spec, 60.0);
  const std::string out = readAll(log);
  EXPECT_EQ(code, 1) << out;

  const std::string summary = readAll((run / "summary.txt").string());
  EXPECT_NE(summary.find("outcome: plan upload unanswered\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("seed: 9\n"), std::string::npos) << summary;  // --seed overrides 7
  EXPECT_NE(summary.find("mode: realtime\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("exit_upload: 3\n"), std::string::npos) << summary;  // unanswered
  EXPECT_NE(summary.find("exit_start: not run\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("exit_map: 3\n"), std::string::npos) << summary;  // nobody sent a map
  // The exact command and the build it ran.
  EXPECT_NE(summary.find("command: " + spec.exe + " " + (dir / "scenario.yaml").string() + " --out " +
                         run.string() + " --bin-dir " + bin.string() + " --seed 9 "),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("mcq_version: "), std::string::npos) << summary;
  EXPECT_NE(summary.find("source_commit: "), std::string::npos) << summary;
  EXPECT_NE(summary.find("exit_sim: 0\n"), std::string::npos) << summary;  // stopped by SIGTERM
  EXPECT_NE(summary.find("clean_end: no\n"), std::string::npos) << summary;
  // What depends on the machine is in machine.txt, not in summary.txt.
  const std::string machine = readAll((run / "machine.txt").string());
  EXPECT_NE(machine.find("dds_domain: " + std::to_string(testDomain()) + "\n"), std::string::npos) << machine;
  EXPECT_NE(machine.find("wall_time_s: "), std::string::npos) << machine;
  EXPECT_EQ(summary.find("dds_domain"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("wall_time"), std::string::npos) << summary;

  const std::string expanded = readAll((run / "inputs/plan-expanded.yaml").string());
  EXPECT_EQ(expanded.find("legs.csv"), std::string::npos) << "self-contained: " << expanded;
  const auto flown = ground::parsePlanYaml(expanded, "plan-expanded.yaml");
  ASSERT_EQ(flown.trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(flown.trajectory[1].t_s, 10.0);
  EXPECT_DOUBLE_EQ(flown.trajectory[1].p_H.x(), 2.0);
  for (const char* f : {"inputs/scenario-scenario.yaml", "inputs/plan-plan.yaml", "inputs/world-world.yaml", "telemetry.csv",
                        "events.csv", "logs/ground.log", "logs/flight.log", "sim", "flight"})
    EXPECT_TRUE(fs::exists(run / f)) << f;

  const std::string sim_args = readAll((bin / "sim.args").string());
  EXPECT_NE(sim_args.find("--world " + fs::absolute(dir / "world.yaml").string()), std::string::npos)
      << sim_args;
  EXPECT_NE(sim_args.find("--seed 9"), std::string::npos) << sim_args;
  EXPECT_NE(sim_args.find("--realtime"), std::string::npos) << sim_args;
  EXPECT_NE(sim_args.find("--duration 50"), std::string::npos) << sim_args;
  EXPECT_NE(sim_args.find("--record " + (run / "sim").string()), std::string::npos) << sim_args;
  EXPECT_NE(sim_args.find("stopped"), std::string::npos) << sim_args;
  const std::string flight_args = readAll((bin / "flight.args").string());
  EXPECT_NE(flight_args.find("--log-dir " + (run / "flight").string()), std::string::npos) << flight_args;
  EXPECT_NE(flight_args.find("stopped"), std::string::npos) << flight_args;
  if (!HasFailure()) fs::remove_all(dir);
}

// A scenario's flight_config: checked by mcq_flight's own parser before
// anything starts (a bad file is the scenario's error, with the file's field
// and line), and a good one reaches the flight as --config on the run's copy.
TEST(ScenarioRunner, FlightConfigIsCheckedByTheFlightThenPassedAsItsCopy) {
  const fs::path dir = fs::temp_directory_path() / ("mcq_scenario_tuning_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  writeScript(bin / "mcq_sim", "sim");
  fs::create_symlink(MCQ_FLIGHT_EXE, bin / "mcq_flight");
  fs::create_symlink(MCQ_GROUND_EXE, bin / "mcq_ground");
  std::ofstream(dir / "world.yaml") << "name: stand-in\n";
  std::ofstream(dir / "plan.yaml") << "plan_id: tuning-test\nversion: 1\n";
  std::ofstream(dir / "bad.yaml") << "planner:\n  forward_budgt: 0\n";
  std::ofstream(dir / "scenario.yaml") << "name: tuning-test\nworld: world.yaml\nplan: plan.yaml\n"
                                          "flight_config: bad.yaml\nlockstep: false\nwall_time_limit_s: 60\n";
  const fs::path run = dir / "run";
  const std::string log = (dir / "scenario.log").string();
  ground::app::SpawnSpec spec{MCQ_SCENARIO_EXE,
                              {(dir / "scenario.yaml").string(), "--out", run.string(), "--bin-dir", bin.string(),
                               "--upload-timeout", "1", "--map-timeout", "1", "--domain",
                               std::to_string(testDomain())},
                              log,
                              {}};
  EXPECT_NE(ground::app::runToEnd(spec, 60.0), 0);
  const std::string out = readAll(log);
  EXPECT_NE(out.find("bad.yaml rejected"), std::string::npos) << out;
  EXPECT_NE(out.find("bad.yaml:2: planner.forward_budgt: unknown key"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(bin / "sim.args")) << "the simulator was started with a bad flight_config";

  // Good file: the flight is told, on the copy in the run folder (the stand-in
  // sim never answers, so the run ends unanswered, as above).
  fs::remove(bin / "mcq_flight");
  std::ofstream(bin / "mcq_flight") << "#!/bin/sh\n"
                                       "case \"$*\" in *--print-tuning*) echo 'planner:'; exit 0;; esac\n"
                                       "echo \"$@\" > \"$(dirname \"$0\")/flight.args\"\n"
                                       "trap 'exit 0' TERM\n"
                                       "while :; do sleep 0.05; done\n";
  fs::permissions(bin / "mcq_flight", fs::perms::owner_all);
  std::ofstream(dir / "good.yaml") << "planner:\n  forward_budget: 0\n";
  spec.args.push_back("--flight-config");
  spec.args.push_back((dir / "good.yaml").string());
  fs::remove_all(run);
  EXPECT_EQ(ground::app::runToEnd(spec, 60.0), 1) << readAll(log);
  const fs::path copy = run / "inputs" / "flight-config-good.yaml";
  EXPECT_EQ(readAll(copy.string()), "planner:\n  forward_budget: 0\n");
  const std::string flight_args = readAll((bin / "flight.args").string());
  EXPECT_NE(flight_args.find("--config " + copy.string()), std::string::npos) << flight_args;
  const std::string summary = readAll((run / "summary.txt").string());
  EXPECT_NE(summary.find("flight_config: " + copy.string() + "\n"), std::string::npos) << summary;
  if (!HasFailure()) fs::remove_all(dir);
}

// vehicle: the simulator flies the run's copy of the vehicle file;
// map_snapshot_every_s: passed to a flight that has --map-snapshot-every-s,
// and a flight without it flies on with a warning (final map only).
TEST(ScenarioRunner, VehicleFileAndMapSnapshotsArePassedOn) {
  const fs::path dir = fs::temp_directory_path() / ("mcq_scenario_vehicle_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  writeScript(bin / "mcq_sim", "sim");
  fs::create_symlink(MCQ_GROUND_EXE, bin / "mcq_ground");
  auto flight = [&](bool snapshots) {
    std::ofstream(bin / "mcq_flight", std::ios::trunc)
        << "#!/bin/sh\n"
           "case \"$*\" in *--help*) echo '  --log-dir TEXT'; "
        << (snapshots ? "echo '  --map-snapshot-every-s FLOAT';" : "") << " exit 0;; esac\n"
        << "echo \"$@\" > \"$(dirname \"$0\")/flight.args\"\n"
           "trap 'exit 0' TERM\n"
           "while :; do sleep 0.05; done\n";
    fs::permissions(bin / "mcq_flight", fs::perms::owner_all);
  };
  std::ofstream(dir / "world.yaml") << "name: stand-in\n";
  std::ofstream(dir / "plan.yaml") << "plan_id: vehicle-test\nversion: 1\n";
  std::ofstream(dir / "big.yaml") << "battery:\n  capacity_Wh: 120\n";
  std::ofstream(dir / "scenario.yaml") << "name: vehicle-test\nworld: world.yaml\nplan: plan.yaml\n"
                                          "vehicle: big.yaml\nmap_snapshot_every_s: 20\nlockstep: false\n"
                                          "wall_time_limit_s: 60\n";
  const fs::path run = dir / "run";
  const std::string log = (dir / "scenario.log").string();
  ground::app::SpawnSpec spec{MCQ_SCENARIO_EXE,
                              {(dir / "scenario.yaml").string(), "--out", run.string(), "--bin-dir", bin.string(),
                               "--upload-timeout", "1", "--map-timeout", "1", "--domain",
                               std::to_string(testDomain())},
                              log,
                              {}};
  flight(false);
  EXPECT_EQ(ground::app::runToEnd(spec, 60.0), 1) << readAll(log);
  const fs::path copy = run / "inputs" / "vehicle-big.yaml";
  EXPECT_EQ(readAll(copy.string()), "battery:\n  capacity_Wh: 120\n");
  const std::string sim_args = readAll((bin / "sim.args").string());
  EXPECT_NE(sim_args.find("--vehicle " + copy.string()), std::string::npos) << sim_args;
  EXPECT_EQ(readAll((bin / "flight.args").string()).find("--map-snapshot-every-s"), std::string::npos);
  EXPECT_NE(readAll(log).find("has no --map-snapshot-every-s; only the final map is saved"), std::string::npos)
      << readAll(log);

  flight(true);
  fs::remove_all(run);
  fs::remove(bin / "flight.args");
  EXPECT_EQ(ground::app::runToEnd(spec, 60.0), 1) << readAll(log);
  const std::string flight_args = readAll((bin / "flight.args").string());
  EXPECT_NE(flight_args.find("--map-snapshot-every-s 20"), std::string::npos) << flight_args;
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace mcq::testing
