// Built by the `compile` tier (tests/idl/CMakeLists.txt), never by the
// default build: with MCQ_PAIR_WRONG_TYPE a reader asks the clock topic for
// IMU samples, which the compiler must refuse; without it the same file
// (the right pairing) must compile, so the refusal is the pairing's alone.
#include "dds/node.hpp"
#include "dds/topics.hpp"

void pair(mcq::dds::Node& node) {
#ifdef MCQ_PAIR_WRONG_TYPE
  auto r = node.reader<mcq::msg::ImuSample>(mcq::dds::topics::kClock);
#else
  auto r = node.reader<mcq::msg::SimClock>(mcq::dds::topics::kClock);
#endif
  (void)r;
}
