// mcq_scenario --containers: the podman command lines it runs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "app/container_spec.hpp"

namespace app = mcq::ground::app;

namespace {

bool hasPair(const std::vector<std::string>& v, const std::string& a, const std::string& b) {
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    if (v[i] == a && v[i + 1] == b) return true;
  return false;
}

TEST(ContainerSpec, WrapsHostCommandInPodmanRunWithSharedNetworkIpcAndMounts) {
  const app::SpawnSpec host{"/build/bin/mcq_sim", {"--world", "/w/straight.yaml", "--domain", "7"}, "/run/logs/sim.log",
                            {{"MCQ_DOMAIN", "7"}}};
  const auto c = app::containerized(host, {"/usr/bin/podman", "localhost/mcq_sim:latest", "mcq-sim-7", {"/run"}, {"/w"}});
  EXPECT_EQ(c.exe, "/usr/bin/podman");
  EXPECT_EQ(c.log_path, "/run/logs/sim.log");
  ASSERT_GE(c.args.size(), 4u);
  EXPECT_EQ(c.args[0], "--runtime");
  EXPECT_EQ(c.args[1], "runc");
  EXPECT_EQ(c.args[2], "run");
  EXPECT_TRUE(hasPair(c.args, "--name", "mcq-sim-7"));
  EXPECT_TRUE(hasPair(c.args, "--ulimit", "nofile=1024:1024"));
  EXPECT_NE(std::find(c.args.begin(), c.args.end(), "--network=host"), c.args.end());
  EXPECT_NE(std::find(c.args.begin(), c.args.end(), "--ipc=host"), c.args.end());
  EXPECT_NE(std::find(c.args.begin(), c.args.end(), "--rm"), c.args.end());
  EXPECT_TRUE(hasPair(c.args, "-v", "/run:/run"));
  EXPECT_TRUE(hasPair(c.args, "-v", "/w:/w:ro"));
  EXPECT_TRUE(hasPair(c.args, "-e", "MCQ_DOMAIN=7"));
  // The image, then the host process's arguments unchanged (its entrypoint is the binary).
  const auto img = std::find(c.args.begin(), c.args.end(), "localhost/mcq_sim:latest");
  ASSERT_NE(img, c.args.end());
  EXPECT_EQ(std::vector<std::string>(img + 1, c.args.end()), host.args);
  // No podman option after the image: they would reach mcq_sim instead.
  EXPECT_EQ(std::find(img, c.args.end(), "--network=host"), c.args.end());
}

TEST(ContainerSpec, RemovalAndImageCheck) {
  const auto rm = app::containerRemoval("/usr/bin/podman", "mcq-flight-7");
  EXPECT_TRUE(hasPair(rm.args, "--ignore", "mcq-flight-7"));
  const auto chk = app::imageCheck("/usr/bin/podman", "localhost/mcq_flight:latest");
  EXPECT_EQ(chk.args, (std::vector<std::string>{"image", "exists", "localhost/mcq_flight:latest"}));
}

TEST(ContainerSpec, StaleImagesAreNamed) {
  const auto q = app::imageDigestQuery("/usr/bin/podman", "localhost/mcq_sim:latest", "/tmp/d.txt");
  EXPECT_EQ(q.args, (std::vector<std::string>{"image", "inspect", "--format",
                                              "{{index .Labels \"mcq.binary.sha256\"}}", "localhost/mcq_sim:latest"}));
  EXPECT_EQ(q.log_path, "/tmp/d.txt");
  const std::string a(64, 'a'), b = std::string(63, 'a') + "b";
  EXPECT_EQ(app::digestIn(a + "  /x/bin/mcq_sim\n"), a) << "sha256sum's output";
  EXPECT_EQ(app::digestIn("<no value>\n"), "") << "podman's answer for an image without the label";
  EXPECT_EQ(app::digestIn("xyz " + std::string(64, 'g')), "");
  EXPECT_EQ(app::staleImageReason("img", a, "/b/mcq_sim", a), "");
  const auto other = app::staleImageReason("img", a, "/b/mcq_sim", b);
  EXPECT_NE(other.find("holds another mcq_sim than /b/mcq_sim"), std::string::npos) << other;
  EXPECT_NE(other.find("./mcq container build"), std::string::npos) << other;
  EXPECT_NE(app::staleImageReason("img", "", "/b/mcq_sim", a).find("carries no binary digest"), std::string::npos);
  EXPECT_NE(app::staleImageReason("img", a, "/b/mcq_sim", "").find("cannot read"), std::string::npos);
}

TEST(ContainerSpec, MissingPodmanIsAClearError) {
  try {
    app::findPodman("/nonexistent-a:/nonexistent-b");
    FAIL() << "no error";
  } catch (const app::ProcessError& e) {
    EXPECT_NE(std::string(e.what()).find("podman not found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("./mcq setup"), std::string::npos) << e.what();
  }
  // The first executable podman along PATH.
  const auto dir = std::filesystem::temp_directory_path() / ("mcq-podman-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "podman") << "#!/bin/sh\n"; }
  std::filesystem::permissions(dir / "podman", std::filesystem::perms::owner_all);
  EXPECT_EQ(app::findPodman("/nonexistent:" + dir.string()), (dir / "podman").string());
  std::filesystem::remove_all(dir);
}

}  // namespace
