#pragma once
// A DDS domain for this test process that no other test uses at the same
// time: the first of 201..232 whose lock file this process can flock. (The
// lead's sim tests use 100..199, the flight tests 1..99, mcq_scenario picks
// 1..200: ours stay apart from all of them.) The lock lives as long as the
// process; the kernel drops it when the process ends, however it ends.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <string>

namespace mcq::testing {

inline int testDomain() {
  static const int domain = [] {
    for (int d = 201; d <= 232; ++d) {
      const std::string p = "/tmp/mcq_test_domain_" + std::to_string(d) + ".lock";
      const int fd = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open on purpose
      ::close(fd);
    }
    return 201 + static_cast<int>(::getpid() % 32);  // all 32 busy: best effort
  }();
  return domain;
}

}  // namespace mcq::testing
