#pragma once
// Errors for bad external input (configuration values, estimates): each names the field.
#include <stdexcept>
#include <string>

namespace mcq::control {

class ControlConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ControlInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mcq::control
