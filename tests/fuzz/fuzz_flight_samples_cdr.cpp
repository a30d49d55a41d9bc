// The flight's handlers of the simulator's samples and of the ground's
// commands, fed CDR bytes as DDS samples would carry them. The first byte
// picks the message (VehicleState, ImuSample, SimClock, LidarScan,
// BatteryState, MissionCommand); the rest is the CDR payload with its
// encapsulation header. Malformed CDR is refused by fastcdr's exceptions
// (what the DDS layer drops); a sample that deserialises goes through the
// flight's checks (flight/app/convert.hpp, the command gate), which may refuse
// it with a reason but may not throw, crash or trip a sanitizer.
#include <cstdint>
#include <string>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include "app/convert.hpp"
#include "fuzz_target.hpp"
#include "mission/command_gate.hpp"

namespace {

template <class Msg>
bool decode(const std::string& bytes, Msg& msg) {
  std::string copy = bytes;
  eprosima::fastcdr::FastBuffer buffer(copy.data(), copy.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    msg.deserialize(cdr);
    return true;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::exception& e) {
    mcq::fuzz::finding(e);
  }
}

void handle(std::uint8_t kind, const std::string& bytes) {
  using namespace mcq;
  switch (kind % 6) {
    case 0: {
      msg::VehicleState m;
      autonomy::VehicleEstimate out;
      if (decode(bytes, m)) (void)flight::toEstimate(m, out);
      break;
    }
    case 1: {
      msg::ImuSample m;
      control::ImuReading out;
      if (decode(bytes, m)) (void)flight::toImu(m, out);
      break;
    }
    case 2: {
      msg::SimClock m;
      if (decode(bytes, m)) (void)flight::checkClock(m);
      break;
    }
    case 3: {
      msg::LidarScan m;
      if (decode(bytes, m) && !flight::checkScan(m)) {
        onboard::LidarScanSample out;
        flight::toScanSample(m, out);
      }
      break;
    }
    case 4: {
      msg::BatteryState m;
      autonomy::BatteryReading out;
      if (decode(bytes, m)) (void)flight::toBattery(m, out);
      break;
    }
    default: {
      msg::MissionCommand m;
      if (!decode(bytes, m)) break;
      const auto c = flight::toCommandEnvelope(m);
      if (!c) break;  // refused: unknown kind
      mission::CommandGate gate;
      const mission::PlanRef accepted{"plan", 1};
      (void)gate.admit(*c, 1'000'000'000, accepted);
      (void)gate.admit(*c, 1'000'000'000, accepted);  // the same again: a replay
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  try {
    handle(data[0], std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  } catch (const std::exception& e) {
    mcq::fuzz::finding(e);
  }
  return 0;
}
