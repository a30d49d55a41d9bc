#include "mission_harness.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "../child_process.hpp"
#include "../test_domain.hpp"
#include "dds/node.hpp"
#include "dds/conversions.hpp"
#include "mcq_commonPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mission/command.hpp"

namespace mcq::testing {

namespace dds = mcq::dds;
namespace msg = mcq::msg;
namespace topics = dds::topics;

int testDomain(int) { return reserveTestDomain(1, 99); }

std::size_t MissionRunResult::collisions() const {
  return static_cast<std::size_t>(std::count(sim_event_codes.begin(), sim_event_codes.end(), "collision"));
}

MissionRunResult runMission(const MissionRunOptions& o,
                            const std::function<void(int, const MissionRunResult&)>& on_tick) {
  MissionRunResult res;
  const auto wall0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(o.run_dir);
  const int domain = testDomain(0);
  ::setenv("MCQ_DOMAIN", std::to_string(domain).c_str(), 1);

  dds::Node node("test_ground", domain, dds::topology::Process::Ground);
  auto plan_w = node.writer(topics::kPlan);
  auto plan_ack_r = node.reader(topics::kPlanAck);
  auto cmd_w = node.writer(topics::kCommand);
  auto cmd_ack_r = node.reader(topics::kCommandAck);
  auto status_r = node.reader(topics::kStatus);
  auto sim_ev_r = node.reader(topics::kSimEvent);
  auto flight_ev_r = node.reader(topics::kFlightEvent);

  std::vector<std::string> sim_args = {MCQ_SIM_BIN, "--world", o.world, "--seed", std::to_string(o.seed),
                                       "--duration", std::to_string(o.sim_duration_s), "--record",
                                       o.run_dir + "/sim", "--peer-timeout", "120"};
  if (o.realtime) sim_args.push_back("--realtime");
  sim_args.insert(sim_args.end(), o.sim_args.begin(), o.sim_args.end());
  std::vector<std::string> flight_args = {MCQ_FLIGHT_BIN, "--log-dir", o.run_dir + "/flight"};
  flight_args.insert(flight_args.end(), o.flight_args.begin(), o.flight_args.end());
  ChildProcess flight(flight_args, o.run_dir + "/flight.log");
  ChildProcess sim(sim_args, o.run_dir + "/sim.log");

  auto plan = dds::planToMsg(o.plan, 0);
  plan_w.write(plan);
  bool sent_start = false, have_plan_ack = false, airborne = false;
  int last_phase = -1;
  const std::uint32_t start_id = 1;
  msg::PlanAck pack;
  msg::CommandAck cack;
  msg::MissionStatus st;
  msg::Event ev;
  const auto deadline = wall0 + o.wall_limit;
  while (std::chrono::steady_clock::now() < deadline) {
    node.wait(std::chrono::milliseconds(100));
    while (plan_ack_r.take(pack)) {
      if (pack.plan_id() != o.plan.plan_id || pack.version() != o.plan.version) continue;
      have_plan_ack = true;
      res.plan_accepted = pack.accepted();
      res.plan_reason = pack.reason();
    }
    if (have_plan_ack && !res.plan_accepted) break;
    // Start once the flight stack flies on the simulator's clock (its status
    // says so): a start before its first state is rightly refused.
    if (have_plan_ack && !sent_start && !res.status.empty()) {
      msg::MissionCommand c;
      c.command_id(start_id);
      c.issuer("test");
      c.kind(msg::CMD_START);
      c.sequence_number(1);
      c.expires_t_ns(static_cast<std::int64_t>((res.status.back().t_s + 30.0) * 1e9));
      c.plan_id(o.plan.plan_id);
      c.plan_version(o.plan.version);
      cmd_w.write(c);
      sent_start = true;
    }
    while (cmd_ack_r.take(cack)) {
      if (cack.command_id() == start_id && cack.issuer() == "test") {
        res.start_accepted = cack.accepted();
        res.start_reason = cack.reason();
      }
    }
    while (sim_ev_r.take(ev)) res.sim_event_codes.push_back(ev.code());
    while (flight_ev_r.take(ev)) {
      res.flight_event_codes.push_back(ev.code());
      res.flight_event_texts.push_back(ev.text());
    }
    while (status_r.take(st)) {
      StatusSample s;
      s.t_s = static_cast<double>(st.stamp().t_ns()) * 1e-9;
      s.phase = static_cast<int>(st.phase());
      s.p_W = {st.p_W().x(), st.p_W().y(), st.p_W().z()};
      s.explored_volume_m3 = st.explored_volume_m3();
      s.battery_soc = st.battery_soc();
      s.repositions = st.repositions();
      s.frontiers_direct = st.frontiers_direct();
      s.frontiers_indirect = st.frontiers_indirect();
      s.distance_from_base_m = st.distance_from_base_m();
      s.rejected_samples = st.rejected_samples();
      s.refused_commands = st.refused_commands();
      res.status.push_back(s);
      if (s.phase != last_phase) {
        res.phases.push_back(mission::toString(static_cast<mission::Phase>(s.phase)));
        last_phase = s.phase;
      }
      const auto ph = static_cast<mission::Phase>(s.phase);
      if (mission::isAirborne(ph)) airborne = true;
      if (airborne && (ph == mission::Phase::Landed || ph == mission::Phase::Aborted)) res.landed = true;
    }
    if (on_tick) on_tick(domain, res);
    if (res.landed || !sim.running()) break;
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  // Drain the last events (a collision right before the end must count).
  while (sim_ev_r.take(ev)) res.sim_event_codes.push_back(ev.code());
  sim.terminate();
  res.sim_exit = sim.wait(std::chrono::seconds(30));
  flight.terminate();
  res.flight_exit = flight.wait(std::chrono::seconds(60));
  return res;
}

}  // namespace mcq::testing
