#include "app/container_spec.hpp"

#include <unistd.h>

#include <cctype>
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

SpawnSpec imageDigestQuery(const std::string& podman, const std::string& image, const std::string& log_path) {
  return SpawnSpec{podman,
                   {"image", "inspect", "--format", std::string("{{index .Labels \"") + kBinaryDigestLabel + "\"}}",
                    image},
                   log_path,
                   {}};
}

SpawnSpec fileDigest(const std::string& file, const std::string& log_path) {
  return SpawnSpec{"/usr/bin/sha256sum", {file}, log_path, {}};
}

std::string digestIn(const std::string& output) {
  std::stringstream words(output);
  std::string w;
  while (words >> w) {
    if (w.size() != 64) continue;
    bool hex = true;
    for (char c : w) hex = hex && std::isxdigit(static_cast<unsigned char>(c));
    if (hex) return w;
  }
  return "";
}

std::string staleImageReason(const std::string& image, const std::string& image_digest,
                             const std::string& binary, const std::string& binary_digest) {
  if (binary_digest.empty()) return "cannot read the digest of " + binary;
  if (image_digest.empty())
    return "image " + image + " carries no binary digest (built before ./mcq container build labelled images, "
           "or by hand): rebuild it with ./mcq container build";
  if (image_digest != binary_digest)
    return "image " + image + " holds another " + binary.substr(binary.find_last_of('/') + 1) +
           " than " + binary + " (sha256 " + image_digest.substr(0, 12) + " vs " + binary_digest.substr(0, 12) +
           "): rebuild it with ./mcq container build, or pass --allow-stale-images";
  return "";
}

std::string findPodman(const std::string& path_env) {
  if (std::string exe = findOnPath("podman", path_env); !exe.empty()) return exe;
  throw ProcessError(
      "--containers: podman not found in PATH; install podman and runc (cmake/debian-packages.txt: ./mcq setup), "
      "then build the images: ./mcq container build");
}

}  // namespace mcq::ground::app
