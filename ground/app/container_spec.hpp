#pragma once
// mcq_scenario --containers: the simulator and the flight stack run as
// podman containers (images localhost/mcq_sim, localhost/mcq_flight built by
// `./mcq container build`, docs/containers.md) while the ground stays on the
// host. A SpawnSpec for a host process becomes one for `podman run` of the
// image with the same arguments.
#include <string>
#include <vector>

#include "app/process.hpp"

namespace mcq::ground::app {

struct ContainerRun {
  std::string podman;                 // absolute path of podman
  std::string image;                  // e.g. localhost/mcq_sim:latest (its entrypoint is the binary)
  std::string name;                   // container name, unique per run
  std::vector<std::string> rw_dirs;   // host folders mounted read-write at the same path
  std::vector<std::string> ro_dirs;   // host folders mounted read-only at the same path
};

// `podman --runtime runc run --rm --name N --ulimit ... --network=host
// --ipc=host -v D:D ... -e K=V ... IMAGE ARGS...`, logging where spec logs.
// Why host network and host IPC: Fast DDS talks to a peer on the same host
// through shared memory only, "same host" meaning the same host id, which it
// derives from the IPv4 addresses of the interfaces; so the containers need
// the host's network namespace (same id as the ground) and its /dev/shm (the
// segments). Measured alternatives: --network=none: no discovery; host
// network with a private /dev/shm: no discovery either (docs/containers.md).
SpawnSpec containerized(const SpawnSpec& spec, const ContainerRun& run);

// `podman rm -f NAME` (a container left behind by a killed podman run).
SpawnSpec containerRemoval(const std::string& podman, const std::string& name);

// `podman image exists IMAGE` (exit 0 if it does).
SpawnSpec imageCheck(const std::string& podman, const std::string& image);

// The label `./mcq container build` puts on each image: the sha256 of the
// binary it holds.
inline constexpr const char* kBinaryDigestLabel = "mcq.binary.sha256";

// `podman image inspect --format {{index .Labels "mcq.binary.sha256"}} IMAGE`,
// output to log_path.
SpawnSpec imageDigestQuery(const std::string& podman, const std::string& image, const std::string& log_path);

// `sha256sum FILE`, output to log_path.
SpawnSpec fileDigest(const std::string& file, const std::string& log_path);

// The first 64-hex-digit word of a command's output ("" if none).
std::string digestIn(const std::string& output);

// Empty if the image holds the build tree's binary, else why not (no label:
// built before labels, or by hand; another digest: built from another build).
std::string staleImageReason(const std::string& image, const std::string& image_digest,
                             const std::string& binary, const std::string& binary_digest);

// podman's absolute path from PATH; throws ProcessError saying how to
// install it when there is none.
std::string findPodman(const std::string& path_env);

}  // namespace mcq::ground::app
