#pragma once
// The ground tests' DDS domain: one of 201..232, reserved for the life of the
// test process (the flight tests use 1..99, the simulator's 100..199; the lock
// files are shared with mcq_scenario's own choice, idl/dds/domain_lock.hpp).
#include "../test_domain.hpp"

namespace mcq::testing {

inline int testDomain() {
  static const int domain = reserveTestDomain(201, 232);
  return domain;
}

}  // namespace mcq::testing
