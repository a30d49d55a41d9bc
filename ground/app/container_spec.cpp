#include "app/container_spec.hpp"

#include <unistd.h>

#include <sstream>

namespace mcq::ground::app {

namespace {
// runc: crun fails on the project's machines. The ulimits: with podman's
// default open-files limit runc refuses to start here ("error setting
// rlimit type 7: operation not permitted").
const std::vector<std::string> kRunPrefix = {"--runtime",        "runc", "run", "--rm", "--ulimit",
                                             "nofile=1024:1024", "--ulimit", "nproc=4096:4096"};
}  // namespace

SpawnSpec containerized(const SpawnSpec& spec, const ContainerRun& run) {
  SpawnSpec out;
  out.exe = run.podman;
  out.log_path = spec.log_path;
  out.args = kRunPrefix;
  for (const char* a : {"--name", run.name.c_str(), "--network=host", "--ipc=host"}) out.args.push_back(a);
  for (const auto& d : run.rw_dirs) {
    out.args.push_back("-v");
    out.args.push_back(d + ":" + d);
  }
  for (const auto& d : run.ro_dirs) {
    out.args.push_back("-v");
    out.args.push_back(d + ":" + d + ":ro");
  }
  // The environment the host process would have had (MCQ_DOMAIN), passed
  // explicitly: a container does not inherit the host's.
  for (const auto& [k, v] : spec.env) {
    out.args.push_back("-e");
    out.args.push_back(k + "=" + v);
  }
  out.args.push_back(run.image);
  out.args.insert(out.args.end(), spec.args.begin(), spec.args.end());
  return out;
}

SpawnSpec containerRemoval(const std::string& podman, const std::string& name) {
  return SpawnSpec{podman, {"--runtime", "runc", "rm", "-f", "--ignore", name}, "", {}};
}

SpawnSpec imageCheck(const std::string& podman, const std::string& image) {
  return SpawnSpec{podman, {"image", "exists", image}, "", {}};
}

std::string findPodman(const std::string& path_env) {
  std::stringstream dirs(path_env);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string exe = dir + "/podman";
    if (::access(exe.c_str(), X_OK) == 0) return exe;
  }
  throw ProcessError(
      "--containers: podman not found in PATH; install podman and runc (cmake/debian-packages.txt: ./mcq setup), "
      "then build the images: ./mcq container build");
}

}  // namespace mcq::ground::app
