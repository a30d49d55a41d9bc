// Writes the plan_cdr seed corpus: the shipped plans as the ground publishes
// them (dds/conversions.hpp planToMsg, CDR with its encapsulation header).
// Run again after the plan's IDL changes:
//   build/bin/make_plan_cdr_seeds tests/fuzz/corpus/plan_cdr ground/plans/*.yaml
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "dds/conversions.hpp"
#include "mcq_missionPubSubTypes.h"
#include "plan/plan_yaml.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT_DIR PLAN.yaml...\n", argv[0]);
    return 2;
  }
  std::filesystem::create_directories(argv[1]);
  for (int i = 2; i < argc; ++i) {
    const auto plan = mcq::ground::loadPlanYaml(argv[i]);
    mcq::msg::MissionPlan m = mcq::dds::planToMsg(plan, 0);
    mcq::msg::MissionPlanPubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
    if (!type.serialize(&m, &payload)) return 3;
    const auto out = std::filesystem::path(argv[1]) / (std::filesystem::path(argv[i]).stem().string() + ".cdr");
    std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char*>(payload.data), payload.length);
    std::printf("%s: %u bytes\n", out.c_str(), payload.length);
  }
  return 0;
}
