// Mission plan YAML (mcq_ground validate / upload): refused only with a PlanError.
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "plan/plan_error.hpp"
#include "plan/plan_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mcq::fuzz::expectOnly<mcq::ground::PlanError>([&] {
    const auto plan = mcq::ground::parsePlanYaml(text, "<fuzz>", "/nonexistent");
    // An accepted plan round-trips through its YAML form.
    (void)mcq::ground::parsePlanYaml(mcq::ground::planToYaml(plan), "<round trip>", "/nonexistent");
  });
  return 0;
}
