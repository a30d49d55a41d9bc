#pragma once
// The world description read from a world YAML file (schema in docs/world.md).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "world/world_error.hpp"

namespace mcq::world {

// A place where tubes meet or end (metres, world frame W, z up).
struct NodeSpec {
  std::string id;
  Eigen::Vector3d pos_W{Eigen::Vector3d::Zero()};
};

// A tube between two nodes; its radius varies linearly from 'from' to 'to'.
struct TubeSpec {
  std::string from;
  std::string to;
  double radius_from_m{0.0};
  double radius_to_m{0.0};
};

struct WorldSpec {
  std::string name;
  std::uint64_t seed{0};
  double roughness_m{0.0};  // amplitude of the wall-radius noise
  int boulders{0};          // number of boulders on the tube floors
  std::vector<NodeSpec> nodes;
  std::vector<TubeSpec> tubes;
  std::string skylight;     // node id of the entrance
  Eigen::Vector3d start_pos_W{Eigen::Vector3d::Zero()};
  double start_yaw_rad{0.0};

  // Index of a node by id, or -1.
  int nodeIndex(const std::string& id) const;
};

// Reads and validates a world file. Throws WorldError naming the field (and the
// YAML line) on: unreadable/empty file, missing or mistyped field, unknown node
// id, radius <= 0, zero-length tube, duplicate node id, start outside every tube.
WorldSpec loadWorldYaml(const std::string& path);

// Same from YAML text; 'source' names the text in error messages.
WorldSpec parseWorldYaml(const std::string& yaml_text, const std::string& source = "<string>");

// Checks a spec built in code (the same checks as the loader, without lines).
void validateWorldSpec(const WorldSpec& spec);
// All checks but the start position (what the cave geometry itself needs).
void validateWorldGeometry(const WorldSpec& spec);

}  // namespace mcq::world
