// The test bench's fault list (scenario faults:, mcq_sim --faults): refused
// only with a FaultError.
#include <cstdint>
#include <string>

#include "faults/fault_yaml.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mcq::fuzz::expectOnly<mcq::sim::FaultError>([&] { (void)mcq::sim::parseFaultsYaml(text, "<fuzz>"); });
  return 0;
}
