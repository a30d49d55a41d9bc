// The vehicle file (scenario vehicle:, mcq_sim --vehicle): refused only with
// a ParamsError. The parser reads a path: the input goes through a memory file.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include "dynamics/vehicle_params.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = ::memfd_create("vehicle.yaml", 0);
  if (fd < 0) return 0;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  mcq::fuzz::expectOnly<mcq::dynamics::ParamsError>(
      [&] { (void)mcq::dynamics::VehicleParams::fromYaml(path); });
  ::close(fd);
  return 0;
}
