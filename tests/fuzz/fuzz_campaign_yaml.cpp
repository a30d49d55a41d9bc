// Campaign YAML (mcq_campaign): refused only with a ScenarioError.
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "plan/campaign_yaml.hpp"
#include "plan/plan_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mcq::fuzz::expectOnly<mcq::ground::PlanError>([&] {
    (void)mcq::ground::parseCampaignYaml(text, MCQ_SOURCE_DIR "/ground/campaigns", "<fuzz>", MCQ_SOURCE_DIR);
  });
  return 0;
}
