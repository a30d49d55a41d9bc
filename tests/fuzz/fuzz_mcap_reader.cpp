// The MCAP reader of `mcq_ground replay` (ground/mcap/mcap_reader.hpp): any
// file is read to its end or refused with an McapError. The reader takes a
// path: the input goes through a memory file.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "mcap/mcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = ::memfd_create("mission.mcap", 0);
  if (fd < 0) return 0;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  mcq::fuzz::expectOnly<mcq::ground::mcap::McapError>([&] {
    mcq::ground::mcap::McapReader reader(path);
    mcq::ground::mcap::MessageView m;
    std::size_t bytes = 0;
    while (reader.next(m)) bytes += m.size;  // every message's bytes are within the file
    (void)bytes;
  });
  ::close(fd);
  return 0;
}
