// The world file (scenario world:, mcq_sim --world): parsed and validated as
// the simulator does before it builds the mesh; refused only with a
// WorldError naming the field. (Building the mesh is not fuzzed: a valid
// world of any size is the simulator's to build.)
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "world/world_error.hpp"
#include "world/world_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mcq::fuzz::expectOnly<mcq::world::WorldError>([&] {
    const auto spec = mcq::world::parseWorldYaml(text, "fuzz.yaml");
    mcq::world::validateWorldSpec(spec);
  });
  return 0;
}
