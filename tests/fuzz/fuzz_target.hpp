#pragma once
// What every fuzz target shares: a parser may refuse its input only with its
// own error type, the one the tools turn into a message naming the field;
// anything else escaping (another exception, a crash, a sanitizer report) is
// a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

namespace mcq::fuzz {

[[noreturn]] inline void finding(const std::exception& e) {
  std::fprintf(stderr, "finding: %s escaped: %s\n", typeid(e).name(), e.what());
  std::abort();
}

// Runs f; Allowed (the parser's error) is the expected refusal.
template <class Allowed, class F>
void expectOnly(F&& f) {
  try {
    f();
  } catch (const Allowed&) {
  } catch (const std::exception& e) {
    finding(e);
  }
}

// The input as a file, for parsers that read a path: a memory file (no
// disk), closed when this goes.
class MemoryFile {
 public:
  MemoryFile(const char* name, const std::uint8_t* data, std::size_t size) : fd_(::memfd_create(name, 0)) {
    for (std::size_t done = 0; fd_ >= 0 && done < size;) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
  }
  ~MemoryFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  bool ok() const { return fd_ >= 0; }
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

}  // namespace mcq::fuzz
