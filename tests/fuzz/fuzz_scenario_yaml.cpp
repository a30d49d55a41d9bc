// Scenario YAML (mcq_scenario): refused only with a ScenarioError.
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "plan/plan_error.hpp"
#include "plan/scenario_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mcq::fuzz::expectOnly<mcq::ground::PlanError>(
      [&] { (void)mcq::ground::parseScenarioYaml(text, MCQ_SOURCE_DIR "/ground/scenarios", {}, "<fuzz>"); });
  return 0;
}
