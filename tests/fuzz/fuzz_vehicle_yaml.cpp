// The vehicle file (scenario vehicle:, mcq_sim --vehicle): refused only with
// a ParamsError. The parser reads a path: the input goes through a memory file.
#include <cstdint>

#include "dynamics/vehicle_params.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const mcq::fuzz::MemoryFile file("vehicle.yaml", data, size);
  if (!file.ok()) return 0;
  mcq::fuzz::expectOnly<mcq::dynamics::ParamsError>(
      [&] { (void)mcq::dynamics::VehicleParams::fromYaml(file.path()); });
  return 0;
}
