#pragma once
#include <stdexcept>

namespace mcq::explorer {

/// Thrown for an invalid explorer configuration; what() names the field.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mcq::explorer
