#pragma once
// A DDS domain for one integration-test run that no concurrently running test
// uses: ctest runs test cases as parallel processes, and two runs on one
// domain would talk to each other. Each call reserves a free domain in
// [lo, hi] with an exclusive lock file held until the process exits.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace mcq::testing {

inline int reserveTestDomain(int lo, int hi) {
  const int span = hi - lo + 1;
  const int start = static_cast<int>(::getpid() % span);
  for (int i = 0; i < span; ++i) {
    const int d = lo + (start + i) % span;
    const std::string path = "/tmp/mcq-test-domain-" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: the lock lives with the process
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain for the test in " + std::to_string(lo) + ".." + std::to_string(hi));
}

}  // namespace mcq::testing
