// The flight's plan handler fed CDR bytes as a DDS sample would carry them:
// deserialise a MissionPlan (fastcdr), convert it (dds/conversions.hpp) and
// validate it as the flight does. Malformed CDR is refused by fastcdr's
// exceptions; a sample that deserialises must convert and validate without
// anything escaping.
#include <cstdint>
#include <string>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include "dds/conversions.hpp"
#include "fuzz_target.hpp"
#include "mcq_mission.h"
#include "mission/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  mcq::msg::MissionPlan msg;
  try {
    cdr.read_encapsulation();
    msg.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return 0;  // malformed: what the DDS layer drops
  } catch (const std::exception& e) {
    mcq::fuzz::finding(e);
  }
  try {
    const auto plan = mcq::dds::planFromMsg(msg);
    (void)mcq::mission::validatePlan(plan);
  } catch (const std::exception& e) {
    mcq::fuzz::finding(e);
  }
  return 0;
}
