// DDS-Security over real processes (docs/security.md). While mcq_flight flies
// mcq_sim in lockstep with the build's key folder:
//  - participants without the mission's credentials (no security at all, an
//    identity of another CA, or another vendor's: Cyclone DDS with types from
//    our idl/) send LAND, upload a plan and inject sensor samples: the flight
//    never hears them, the mission flies on and completes (and without
//    security the same Cyclone participant is heard: the control case);
//  - an identity of the mission cannot write what its role does not own (the
//    ground's identity writes no sensor or actuator topic);
//  - a replayed and a stale command from the ground are refused, counted in
//    the status and the flight's summary and reported as events.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "../child_process.hpp"
#include "dds/node.hpp"
#include "mcq_missionPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"
#include "mission/command.hpp"
#include "mission_harness.hpp"
#include "security/security.hpp"

namespace {

namespace msg = mcq::msg;
namespace topics = mcq::dds::topics;
namespace sec = mcq::dds::security;
using mcq::dds::Node;
using mcq::dds::topology::Process;
using mcq::testing::MissionRunOptions;
using mcq::testing::MissionRunResult;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool has(const std::vector<std::string>& v, const char* x) { return std::find(v.begin(), v.end(), x) != v.end(); }

std::size_t count(const std::vector<std::string>& v, const char* x) {
  return static_cast<std::size_t>(std::count(v.begin(), v.end(), x));
}

MissionRunOptions shortMission(const std::string& name) {
  MissionRunOptions o;
  o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml";
  o.plan.plan_id = name;
  o.plan.time_budget_s = 30.0;
  o.sim_duration_s = 200.0;
  o.wall_limit = std::chrono::seconds(400);
  o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/" + name;
  std::filesystem::remove_all(o.run_dir);
  return o;
}

bool exploring(const MissionRunResult& so_far) {
  if (so_far.status.empty()) return false;
  const auto& last = so_far.status.back();
  return static_cast<mcq::mission::Phase>(last.phase) == mcq::mission::Phase::Explore && last.t_s > 10.0;
}

// Participants that try what the ground and the simulator may do: as the
// ground (commands, plans) and as the simulator (sensor samples), each with
// the identity of its role in the key folder given, if any.
struct Intruder {
  Intruder(const std::string& name, int domain, const sec::Settings& s)
      : node(name, domain, Process::Ground, s),
        sensor_node(name + "-sensors", domain, Process::Sim, s),
        command_w(node.writer(topics::kCommand)),
        plan_w(node.writer(topics::kPlan)),
        imu_w(sensor_node.writer(topics::kImu)),
        state_w(sensor_node.writer(topics::kVehicleState)) {}

  void attack(long long t_ns) {
    ++rounds;
    msg::MissionCommand c;
    c.command_id(1000 + rounds);
    c.issuer("intruder");
    c.kind(msg::CMD_LAND);
    c.sequence_number(static_cast<unsigned long long>(1000 + rounds));
    c.expires_t_ns(t_ns + 600000000000LL);
    command_w.write(c);
    msg::MissionPlan p;
    p.plan_id("intruder-plan");
    p.version(static_cast<std::uint32_t>(rounds));
    p.time_budget_s(5.0);
    plan_w.write(p);
    msg::ImuSample imu;  // a "valid" sample that says the vehicle tumbles
    imu.stamp().t_ns(t_ns);
    imu.valid(true);
    imu.w_B().x(40.0);
    imu.q_WB().w(1.0);
    imu_w.write(imu);
    msg::VehicleState st;
    st.stamp().t_ns(t_ns);
    st.valid(true);
    st.p_W().z(50.0);
    st.q_WB().w(1.0);
    state_w.write(st);
  }
  int matched() const { return command_w.matched() + plan_w.matched() + imu_w.matched() + state_w.matched(); }

  Node node, sensor_node;
  mcq::dds::Writer<msg::MissionCommand> command_w;
  mcq::dds::Writer<msg::MissionPlan> plan_w;
  mcq::dds::Writer<msg::ImuSample> imu_w;
  mcq::dds::Writer<msg::VehicleState> state_w;
  int rounds = 0;
};

void expectCompleteMission(const MissionRunResult& r) {
  ASSERT_TRUE(r.start_accepted) << r.start_reason;
  EXPECT_TRUE(r.landed) << ::testing::PrintToString(r.phases);
  for (const char* ph : {"takeoff", "explore", "homing", "landing", "landed"}) EXPECT_TRUE(has(r.phases, ph)) << ph;
  EXPECT_FALSE(has(r.phases, "failsafe")) << ::testing::PrintToString(r.phases);
  EXPECT_FALSE(has(r.phases, "aborted")) << ::testing::PrintToString(r.phases);
  EXPECT_EQ(r.collisions(), 0u);
  ASSERT_FALSE(r.status.empty());
  EXPECT_LT(r.status.back().distance_from_base_m, 1.5);
  EXPECT_EQ(r.flight_exit, 0);
}

TEST(Security, ParticipantsWithoutTheMissionsCredentialsCannotCommandUploadOrInject) {
  const sec::Settings mission = sec::processSettings();
  ASSERT_TRUE(mission.enabled && !mission.keys_dir.empty()) << "the test runs with DDS security on";
  auto o = shortMission("security-outsiders");
  // Another CA's complete key folder: a well-formed identity the mission's
  // CA never signed.
  const std::string other_keys = o.run_dir + "/other-ca-keys";
  sec::makeKeyFolder(other_keys, {2, false, "openssl"});

  std::unique_ptr<Intruder> open, foreign;
  std::unique_ptr<mcq::testing::ChildProcess> cyclone;
  const std::string cyclone_log = o.run_dir + "/cyclone-intruder.log";
  double first_s = -1.0, last_s = -1.0;
  const auto r = mcq::testing::runMission(o, [&](int domain, const MissionRunResult& so_far) {
    if (!open) {
      if (!exploring(so_far)) return;
      open = std::make_unique<Intruder>("intruder-without-security", domain, sec::Settings{false, ""});
      foreign = std::make_unique<Intruder>("intruder-other-ca", domain, sec::Settings{true, other_keys});
      cyclone = std::make_unique<mcq::testing::ChildProcess>(
          std::vector<std::string>{MCQ_CYCLONE_INTRUDER, std::to_string(domain), "40", "100"}, cyclone_log);
      first_s = so_far.status.back().t_s;
    }
    if (open->rounds >= 40) return;  // forty rounds, one a call (at most 100 ms apart)
    const auto t_ns = static_cast<long long>(so_far.status.back().t_s * 1e9);
    open->attack(t_ns);
    foreign->attack(t_ns);
    last_s = so_far.status.back().t_s;
  });
  ASSERT_TRUE(open) << "the mission never reached the exploration";
  // At least ten rounds while the vehicle flew (the harness calls back on
  // every wake-up, at most 100 ms apart).
  EXPECT_GE(open->rounds, 10) << "from t = " << first_s << " to " << last_s << " s";
  // Never matched: nothing they wrote reached anyone.
  EXPECT_EQ(open->matched(), 0);
  EXPECT_EQ(foreign->matched(), 0);
  ASSERT_TRUE(cyclone);
  EXPECT_EQ(cyclone->wait(std::chrono::seconds(60)), 0);
  EXPECT_NE(readText(cyclone_log).find("matched command=0 plan=0 imu=0"), std::string::npos) << readText(cyclone_log);
  // The mission flew to its end: the time budget, home, landed.
  expectCompleteMission(r);
  EXPECT_TRUE(std::any_of(r.flight_event_texts.begin(), r.flight_event_texts.end(),
                          [](const std::string& t) { return t.find("time budget of 30 s reached") != std::string::npos; }));
  // The flight heard nothing of them: one command (the start), one plan
  // (ours), no sample refused, nothing named after them.
  EXPECT_EQ(count(r.flight_event_codes, "command_accepted"), 1u);
  EXPECT_EQ(count(r.flight_event_codes, "command_rejected"), 0u);
  EXPECT_EQ(count(r.flight_event_codes, "command_refused"), 0u);
  EXPECT_EQ(count(r.flight_event_codes, "plan_accepted"), 1u);
  EXPECT_EQ(count(r.flight_event_codes, "plan_rejected"), 0u);
  EXPECT_EQ(count(r.flight_event_codes, "sample_rejected"), 0u);
  EXPECT_EQ(r.status.back().rejected_samples, 0u);
  EXPECT_EQ(r.status.back().refused_commands, 0u);
  const std::string events = readText(o.run_dir + "/flight/events.csv");
  EXPECT_EQ(events.find("intruder"), std::string::npos) << events;
  EXPECT_EQ(events.find("land from"), std::string::npos) << events;
}

// The control case of the Cyclone participant above: without security on
// our side it is heard (the attack the mission's security stops).
TEST(Security, CycloneWithoutCredentialsIsHeardWhereSecurityIsOff) {
  const int domain = mcq::testing::testDomain(0);
  Node open("unsecured-flight", domain, Process::Flight, sec::Settings{false, ""});
  auto cmd_r = open.reader(topics::kCommand);
  auto plan_r = open.reader(topics::kPlan);
  auto imu_r = open.reader(topics::kImu);
  const std::string dir = std::string(MCQ_BINARY_DIR) + "/test-runs/security-cyclone-control";
  std::filesystem::create_directories(dir);
  mcq::testing::ChildProcess cyclone({MCQ_CYCLONE_INTRUDER, std::to_string(domain), "150", "100"},
                                     dir + "/cyclone-intruder.log");
  msg::MissionCommand c;
  msg::MissionPlan p;
  msg::ImuSample s;
  bool got_cmd = false, got_plan = false, got_imu = false;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!(got_cmd && got_plan && got_imu) && std::chrono::steady_clock::now() < end) {
    open.wait(std::chrono::milliseconds(200));
    while (cmd_r.take(c)) got_cmd = got_cmd || (c.kind() == msg::CMD_LAND && c.issuer() == "cyclone-intruder");
    while (plan_r.take(p)) got_plan = got_plan || p.plan_id() == "cyclone-intruder-plan";
    while (imu_r.take(s)) got_imu = got_imu || s.w_B().x() == 40.0;
  }
  cyclone.terminate();
  cyclone.wait(std::chrono::seconds(10));
  EXPECT_TRUE(got_cmd) << "no LAND from the Cyclone participant";
  EXPECT_TRUE(got_plan) << "no plan from the Cyclone participant";
  EXPECT_TRUE(got_imu) << "no IMU sample from the Cyclone participant";
}

TEST(Security, AnIdentityWritesOnlyWhatItsRoleOwns) {
  const int domain = mcq::testing::testDomain(0);
  const sec::Settings mission = sec::processSettings();
  ASSERT_TRUE(mission.enabled);
  Node ground("ground-role", domain, Process::Ground, mission);
  for (auto attempt : {+[](Node& n) { n.writer(topics::kImu); }, +[](Node& n) { n.writer(topics::kVehicleState); },
                       +[](Node& n) { n.writer(topics::kClock); }, +[](Node& n) { n.writer(topics::kLidarLockstep); },
                       +[](Node& n) { n.writer(topics::kBattery); }, +[](Node& n) { n.writer(topics::kActuators); },
                       +[](Node& n) { n.writer(topics::kStatus); }, +[](Node& n) { n.writer(topics::kCommandAck); },
                       // The live view's topics are the flight's (docs/foxglove.md).
                       +[](Node& n) { n.writer(topics::kViewFrontiers); }, +[](Node& n) { n.writer(topics::kViewMap); }}) {
    try {
      attempt(ground);
      ADD_FAILURE() << "the ground's identity made a writer its permissions do not allow";
    } catch (const mcq::dds::DdsError& e) {
      EXPECT_NE(std::string(e.what()).find("the permissions of mcq_ground do not allow writing it"), std::string::npos)
          << e.what();
    }
  }
  // What it owns it may write.
  EXPECT_NO_THROW(ground.writer(topics::kCommand));
  EXPECT_NO_THROW(ground.writer(topics::kPlan));
  // The simulator's identity commands nothing; the flight's uploads nothing.
  Node sim("sim-role", domain, Process::Sim, mission);
  EXPECT_THROW(sim.writer(topics::kCommand), mcq::dds::DdsError);
  EXPECT_THROW(sim.writer(topics::kPlan), mcq::dds::DdsError);
  EXPECT_NO_THROW(sim.writer(topics::kImu));
  Node flight("flight-role", domain, Process::Flight, mission);
  EXPECT_THROW(flight.writer(topics::kPlan), mcq::dds::DdsError);
  EXPECT_THROW(flight.writer(topics::kImu), mcq::dds::DdsError);
  EXPECT_NO_THROW(flight.writer(topics::kActuators));
  EXPECT_NO_THROW(flight.writer(topics::kViewFrontiers));
  EXPECT_NO_THROW(flight.writer(topics::kViewPath));
  EXPECT_NO_THROW(flight.writer(topics::kViewMap));
  EXPECT_THROW(sim.writer(topics::kViewMap), mcq::dds::DdsError);
  // The ground reads them.
  EXPECT_NO_THROW(ground.reader(topics::kViewMap));
}

TEST(Security, AKeyFolderThatCannotServeIsNamedBeforeAnythingStarts) {
  const std::string dir = std::string(MCQ_BINARY_DIR) + "/test-runs/security-bad-keys";
  std::filesystem::remove_all(dir);
  auto message = [](const std::string& d, Process role) {
    try {
      sec::checkRoleFiles(d, role);
    } catch (const sec::SecurityError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("", Process::Flight).find("no key folder is given"), std::string::npos);
  EXPECT_NE(message(dir, Process::Flight).find("does not exist"), std::string::npos);
  sec::makeKeyFolder(dir, {1, true, "openssl"});
  EXPECT_EQ(message(dir, Process::Flight), "(accepted)");
  const std::string other = dir + "-other";
  std::filesystem::remove_all(other);
  sec::makeKeyFolder(other, {1, false, "openssl"});
  // Permissions signed by another CA.
  std::filesystem::copy_file(other + "/permissions_sim.p7s", dir + "/permissions_sim.p7s",
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_NE(message(dir, Process::Sim).find("permissions_sim.p7s is not signed by the folder's CA"), std::string::npos)
      << message(dir, Process::Sim);
  // Another role's permissions under this role's name.
  std::filesystem::copy_file(dir + "/permissions_flight.p7s", dir + "/permissions_ground.p7s",
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_NE(message(dir, Process::Ground).find("grant nothing to 'CN=mcq_ground,O=MCQ'"), std::string::npos)
      << message(dir, Process::Ground);
  // Another CA's certificate in place of the mission's.
  std::filesystem::copy_file(other + "/ground_cert.pem", dir + "/ground_cert.pem",
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_NE(message(dir, Process::Ground).find("ground_cert.pem is not signed by the CA"), std::string::npos)
      << message(dir, Process::Ground);
  // An expired identity: the flight's key certified again by the folder's CA,
  // valid until yesterday.
  const std::string sh = "cd '" + dir + "' && openssl req -new -key flight_key.pem -subj /O=MCQ/CN=mcq_flight -out x.csr" +
                         " >/dev/null 2>&1 && openssl x509 -req -in x.csr -CA ca_cert.pem -CAkey ca_key.pem -set_serial 99" +
                         " -days -1 -out flight_cert.pem >/dev/null 2>&1";
  ASSERT_EQ(std::system(sh.c_str()), 0) << sh;
  EXPECT_NE(message(dir, Process::Flight).find("identity certificate " + dir + "/flight_cert.pem expired on"),
            std::string::npos)
      << message(dir, Process::Flight);
  // A missing private key (checked before the permissions), and a
  // participant asked to use the folder.
  std::filesystem::remove(dir + "/sim_key.pem");
  EXPECT_NE(message(dir, Process::Sim).find("private key " + dir + "/sim_key.pem is missing"), std::string::npos)
      << message(dir, Process::Sim);
  try {
    Node n("bad-keys", mcq::testing::testDomain(0), Process::Sim, sec::Settings{true, dir});
    ADD_FAILURE() << "a participant was made without its private key";
  } catch (const sec::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("sim_key.pem is missing"), std::string::npos) << e.what();
  }
}

TEST(Security, ReplayedAndStaleCommandsAreRefusedCountedAndReported) {
  auto o = shortMission("security-replay");
  std::unique_ptr<Node> ground;
  std::optional<mcq::dds::Writer<msg::MissionCommand>> cmd_w;
  std::optional<mcq::dds::Reader<msg::CommandAck>> ack_r;
  std::vector<msg::CommandAck> acks;
  int sent = 0;
  const auto r = mcq::testing::runMission(o, [&](int domain, const MissionRunResult& so_far) {
    if (!ground) {
      if (!exploring(so_far)) return;
      ground = std::make_unique<Node>("test_ground_2", domain, Process::Ground);
      cmd_w.emplace(ground->writer(topics::kCommand));
      ack_r.emplace(ground->reader(topics::kCommandAck));
    }
    msg::CommandAck a;
    while (ack_r->take(a)) acks.push_back(a);
    if (sent == 2 || cmd_w->matched() == 0 || ack_r->matched() == 0) return;
    const auto now_ns = static_cast<long long>(so_far.status.back().t_s * 1e9);
    msg::MissionCommand c;
    if (sent == 0) {
      // The harness's start was the issuer "test"'s sequence 1: again is a replay.
      c.command_id(900);
      c.issuer("test");
      c.kind(msg::CMD_LAND);
      c.sequence_number(1);
      c.expires_t_ns(now_ns + 60000000000LL);
    } else {
      // Expired a second ago (mission time).
      c.command_id(901);
      c.issuer("operator");
      c.kind(msg::CMD_LAND);
      c.sequence_number(5);
      c.expires_t_ns(now_ns - 1000000000LL);
    }
    cmd_w->write(c);
    ++sent;
  });
  ASSERT_TRUE(ground) << "the mission never reached the exploration";
  ASSERT_EQ(sent, 2);
  // Neither landed the vehicle: the mission flew to its end.
  expectCompleteMission(r);
  EXPECT_EQ(count(r.flight_event_codes, "command_accepted"), 1u);  // the start
  EXPECT_EQ(count(r.flight_event_codes, "command_refused"), 2u);
  EXPECT_EQ(r.status.back().refused_commands, 2u);
  // Refused in the acks, with the reason.
  msg::CommandAck a;
  while (ack_r->take(a)) acks.push_back(a);
  auto ack = [&](unsigned id) -> const msg::CommandAck* {
    for (const auto& x : acks)
      if (x.command_id() == id) return &x;
    return nullptr;
  };
  ASSERT_NE(ack(900), nullptr);
  EXPECT_FALSE(ack(900)->accepted());
  EXPECT_NE(ack(900)->reason().find("replay: sequence 1 of test is not above its last, 1"), std::string::npos)
      << ack(900)->reason();
  ASSERT_NE(ack(901), nullptr);
  EXPECT_FALSE(ack(901)->accepted());
  EXPECT_NE(ack(901)->reason().find("stale: expired at mission time"), std::string::npos) << ack(901)->reason();
  // Reported: the flight's events and its summary.
  const std::string events = readText(o.run_dir + "/flight/events.csv");
  EXPECT_NE(events.find("land from test refused: replay"), std::string::npos) << events;
  EXPECT_NE(events.find("land from operator refused: stale"), std::string::npos) << events;
  EXPECT_NE(readText(o.run_dir + "/flight/summary.txt").find("refused_commands: 2 (replayed 1, stale 1)"),
            std::string::npos);
}

}  // namespace
