#pragma once
// A DDS domain for one integration-test run that no concurrently running test
// or scenario uses: ctest runs test cases as parallel processes, and two runs
// on one domain would talk to each other. The lock files are those of
// mcq_scenario's own choice (idl/dds/domain_lock.hpp), so tests and
// hand-started runs keep apart too.
#include <stdexcept>
#include <string>

#include "dds/domain_lock.hpp"

namespace mcq::testing {

inline int reserveTestDomain(int lo, int hi) {
  if (auto d = dds::reserveDomain(lo, hi)) return *d;
  throw std::runtime_error("no free DDS domain for the test in " + std::to_string(lo) + ".." + std::to_string(hi));
}

}  // namespace mcq::testing
