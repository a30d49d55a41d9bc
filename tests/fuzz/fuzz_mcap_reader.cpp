// The MCAP reader of `mcq_ground replay` (ground/mcap/mcap_reader.hpp): any
// file is read to its end or refused with an McapError. The reader takes a
// path: the input goes through a memory file.
#include <cstdint>

#include "fuzz_target.hpp"
#include "mcap/mcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const mcq::fuzz::MemoryFile file("mission.mcap", data, size);
  if (!file.ok()) return 0;
  mcq::fuzz::expectOnly<mcq::ground::mcap::McapError>([&] {
    mcq::ground::mcap::McapReader reader(file.path());
    mcq::ground::mcap::MessageView m;
    while (reader.next(m)) {
    }
  });
  return 0;
}
