#pragma once
// The one exception type of the world library: bad external input (world YAML
// files, meshes, values). Messages name the field (and the YAML line if known).
#include <stdexcept>
#include <string>

namespace mcq::world {

class WorldError : public std::runtime_error {
 public:
  explicit WorldError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace mcq::world
