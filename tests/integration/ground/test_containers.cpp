// mcq_sim and mcq_flight in podman containers, the ground on the host
// (docs/containers.md): images built from this build tree by
// cmake/mcq-container.sh, then `mcq_scenario --containers` flies a short
// mission in the straight tube; it must land, over DDS across the container
// boundary. Without podman the test fails and says so: a container test that
// passes without containers would show nothing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../child_process.hpp"
#include "../test_domain.hpp"

namespace fs = std::filesystem;

namespace {

bool onPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':'))
    if (!d.empty() && ::access((d + "/" + exe).c_str(), X_OK) == 0) return true;
  return false;
}

std::string readFile(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "key: value" of summary.txt.
std::string summaryValue(const std::string& summary, const std::string& key) {
  std::stringstream lines(summary);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  return "";
}

std::string podmanPath() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':'))
    if (!d.empty() && ::access((d + "/podman").c_str(), X_OK) == 0) return d + "/podman";
  return "";
}

TEST(Containers, ShortMissionWithSimAndFlightInContainersLands) {
  ASSERT_TRUE(onPath("podman") && onPath("runc"))
      << "podman and runc are needed for this test and are not installed: ./mcq setup "
         "(cmake/debian-packages.txt lists them)";
  const std::string podman = podmanPath();
  const std::string tag = "test-" + std::to_string(::getpid());
  const std::string run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/containers";
  fs::remove_all(run_dir);
  fs::create_directories(run_dir);

  // Images of the binaries just built, under a tag of this run (parallel
  // runs and the user's :latest are left alone).
  {
    mcq::testing::ChildProcess build({"/bin/bash", std::string(MCQ_SOURCE_DIR) + "/cmake/mcq-container.sh", "build",
                                      MCQ_BINARY_DIR, tag},
                                     run_dir + "/image-build.log");
    ASSERT_EQ(build.wait(std::chrono::seconds(600)), 0) << readFile(run_dir + "/image-build.log");
  }
  const std::string sim_image = "localhost/mcq_sim:" + tag, flight_image = "localhost/mcq_flight:" + tag;

  const int domain = mcq::testing::reserveTestDomain(150, 200);
  int rc = -1;
  {
    mcq::testing::ChildProcess scenario(
        {MCQ_SCENARIO_EXE, std::string(MCQ_SOURCE_DIR) + "/tests/integration/ground/containers.yaml", "--containers",
         "--sim-image", sim_image, "--flight-image", flight_image, "--out", run_dir + "/run", "--domain",
         std::to_string(domain)},
        run_dir + "/scenario.log");
    rc = scenario.wait(std::chrono::seconds(900));
  }
  {
    mcq::testing::ChildProcess rmi({podman, "rmi", "-f", sim_image, flight_image}, run_dir + "/rmi.log");
    rmi.wait(std::chrono::seconds(120));
    fs::remove_all(std::string(MCQ_BINARY_DIR) + "/container/" + tag);
  }
  const std::string summary = readFile(run_dir + "/run/summary.txt");
  EXPECT_EQ(rc, 0) << readFile(run_dir + "/scenario.log") << summary;
  EXPECT_EQ(summaryValue(summary, "outcome"), "landed") << summary;
  EXPECT_EQ(summaryValue(summary, "clean_end"), "yes") << summary;
  // The simulator and the flight stack really ran in containers.
  for (const char* step : {"command_sim", "command_flight"}) {
    const std::string cmd = summaryValue(summary, step);
    EXPECT_EQ(cmd.rfind(podman + " ", 0), 0u) << step << ": " << cmd;
    EXPECT_NE(cmd.find(std::string(step) == "command_sim" ? sim_image : flight_image), std::string::npos) << cmd;
  }
  EXPECT_EQ(summaryValue(summary, "exit_sim"), "0") << summary;
  EXPECT_EQ(summaryValue(summary, "exit_flight"), "0") << summary;
  // The map came across the container boundary too.
  EXPECT_TRUE(fs::exists(run_dir + "/run/map.bt"));
  EXPECT_GT(fs::exists(run_dir + "/run/map.bt") ? fs::file_size(run_dir + "/run/map.bt") : 0u, 1000u);
}

}  // namespace
