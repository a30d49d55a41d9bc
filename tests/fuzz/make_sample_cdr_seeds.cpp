// Writes the flight_samples_cdr seed corpus: one plausible sample of each
// message the target reads, as a DDS writer serialises it (CDR with its
// encapsulation header), after the byte that picks the message. Run again
// after these messages' IDL changes:
//   build/bin/make_sample_cdr_seeds tests/fuzz/corpus/flight_samples_cdr
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "mcq_lidarPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"

namespace {

template <class Type, class Msg>
bool write(const std::filesystem::path& dir, const char* name, unsigned char kind, Msg& m) {
  Type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) return false;
  std::ofstream out(dir / name, std::ios::binary);
  out.put(static_cast<char>(kind));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
  std::printf("%s: %u bytes\n", (dir / name).c_str(), payload.length + 1);
  return true;
}

mcq::msg::Quat unitQuat() {
  mcq::msg::Quat q;
  q.w(1.0);
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);
  using namespace mcq::msg;
  mcq::msg::Stamp stamp;
  stamp.t_ns(5'000'000);

  VehicleState state;
  state.stamp(stamp);
  state.step(1);
  state.q_WB(unitQuat());
  state.valid(true);
  ImuSample imu;
  imu.stamp(stamp);
  imu.step(1);
  imu.q_WB(unitQuat());
  Vec3 f;
  f.z(3.721);
  imu.f_B(f);
  imu.valid(true);
  SimClock clock;
  clock.step(1);
  clock.stamp(stamp);
  clock.dt_ns(5'000'000);
  clock.lockstep(true);
  clock.battery_t_ns(-1);
  clock.state_published(true);
  clock.running(true);
  LidarScan scan;
  scan.stamp(stamp);
  scan.seq(1);
  scan.max_range_m(30.0f);
  scan.rings(16);
  for (int i = 0; i < 8; ++i) {
    LidarPoint p;
    p.x(1.0f + static_cast<float>(i));
    p.y(0.5f);
    p.z(-0.2f);
    p.ring(static_cast<unsigned short>(i));
    scan.points().push_back(p);
  }
  BatteryState battery;
  battery.stamp(stamp);
  battery.soc(0.9);
  battery.capacity_J(1.0e5);
  battery.power_W(300.0);
  MissionCommand command;
  command.stamp(stamp);
  command.command_id(1);
  command.issuer("ground-1");
  command.kind(CommandKind::CMD_START);
  command.sequence_number(1);
  command.expires_t_ns(60'000'000'000);
  command.plan_id("plan");
  command.plan_version(1);

  const bool ok = write<VehicleStatePubSubType>(dir, "state.cdr", 0, state) &&
                  write<ImuSamplePubSubType>(dir, "imu.cdr", 1, imu) &&
                  write<SimClockPubSubType>(dir, "clock.cdr", 2, clock) &&
                  write<LidarScanPubSubType>(dir, "scan.cdr", 3, scan) &&
                  write<BatteryStatePubSubType>(dir, "battery.cdr", 4, battery) &&
                  write<MissionCommandPubSubType>(dir, "command.cdr", 5, command);
  return ok ? 0 : 3;
}
