// The flight's tuning file (mcq_flight --tuning, flight/config/tuning.yaml):
// refused only with a TuningError naming the field, and a refused file
// leaves the tuning as it was.
#include <cstdint>
#include <string>

#include "app/flight_tuning.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string defaults = mcq::flight::flightTuningYaml(mcq::flight::defaultFlightTuning());
  auto tuning = mcq::flight::defaultFlightTuning();
  try {
    mcq::flight::applyFlightTuningYaml(text, "fuzz.yaml", tuning);
  } catch (const mcq::flight::TuningError&) {
    if (mcq::flight::flightTuningYaml(tuning) != defaults) {
      std::fprintf(stderr, "finding: a refused tuning file changed the tuning\n");
      std::abort();
    }
  } catch (const std::exception& e) {
    mcq::fuzz::finding(e);
  }
  return 0;
}
