#pragma once
// Reserving a DDS domain on this machine: two runs on one domain would talk
// to each other (a lockstep run would take another's clock), so every run
// that picks its own domain (mcq_scenario, mcq_campaign, the tests) takes an
// exclusive lock file /tmp/mcq-dds-domain-N.lock for it, held until the
// process exits (the kernel drops it however the process ends). Header-only
// and without Fast DDS: the scenario runner and the tests use it without a
// participant. A domain given by hand (--domain, MCQ_DOMAIN) is not checked.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <optional>
#include <string>
#include <utility>

namespace mcq::dds {

inline std::string domainLockPath(int domain) {
  return "/tmp/mcq-dds-domain-" + std::to_string(domain) + ".lock";
}

// A reserved domain; the lock is given back when this is destroyed (or when
// the process ends, however it ends).
class DomainLock {
 public:
  // The first free domain of [lo, hi], starting at a pid-dependent place
  // (fewer collisions among processes started at once); nullopt if all are taken.
  static std::optional<DomainLock> reserve(int lo, int hi) {
    const int span = hi - lo + 1;
    if (span <= 0) return std::nullopt;
    const int start = static_cast<int>(::getpid() % span);
    for (int i = 0; i < span; ++i) {
      const int d = lo + (start + i) % span;
      const int fd = ::open(domainLockPath(d).c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return DomainLock(d, fd);
      ::close(fd);
    }
    return std::nullopt;
  }
  DomainLock(DomainLock&& o) noexcept : domain_(o.domain_), fd_(o.fd_) { o.fd_ = -1; }
  DomainLock& operator=(DomainLock&& o) noexcept {
    std::swap(domain_, o.domain_);
    std::swap(fd_, o.fd_);
    return *this;
  }
  DomainLock(const DomainLock&) = delete;
  DomainLock& operator=(const DomainLock&) = delete;
  ~DomainLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  int domain() const { return domain_; }
  // Keeps the lock for the rest of the process's life.
  int keepForever() {
    fd_ = -1;
    return domain_;
  }

 private:
  DomainLock(int domain, int fd) : domain_(domain), fd_(fd) {}
  int domain_ = 0;
  int fd_ = -1;
};

// A domain of [lo, hi] reserved for the rest of the process's life.
inline std::optional<int> reserveDomain(int lo, int hi) {
  auto lock = DomainLock::reserve(lo, hi);
  if (!lock) return std::nullopt;
  return lock->keepForever();
}

}  // namespace mcq::dds
