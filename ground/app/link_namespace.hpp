#pragma once
// The ground's own network namespace for a run with link conditions
// (`ground_link: {delay_s, loss}`, docs/ground-link.md). mcq_scenario makes it
// for the run: namespace mcq-g<domain>, joined to the root namespace (where
// the simulator and the flight run) by a veth pair with private addresses,
// 10.231.<domain>.1 (vehicle side) and .2 (ground side), and the delay and
// loss on both ends of the pair, so each direction has them:
//   - tc netem on each end (`tc qdisc add dev X root netem delay D loss L`),
//     where the kernel has it (sch_netem);
//   - else iptables rules in the namespace that queue every packet crossing
//     its end (NFQUEUE) to mcq_link_delay, which drops (L) or lets it go D
//     later; the kernel holds the packets.
// Every ground process that speaks DDS (upload, commands, recorder, map, the
// live view) is started inside (`ip netns exec`), with UDP only
// (MCQ_DDS_UDP_ONLY=1). The namespace and the pair are removed when the
// object goes (a failed or interrupted run too); one left by a run that was
// killed is removed before a new one of the same domain is made.
// Process code: it runs ip, tc, iptables and reads /sys.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/process.hpp"
#include "plan/scenario_yaml.hpp"

namespace mcq::ground::app {

// The names and addresses of a domain's link (pure).
struct LinkNames {
  std::string netns;       // mcq-g<domain>
  std::string vehicle_if;  // mcq-vr<domain>, in the root namespace
  std::string ground_if;   // mcq-vg<domain>, in netns
  std::string vehicle_ip;  // 10.231.<domain>.1
  std::string ground_ip;   // 10.231.<domain>.2
  static LinkNames forDomain(int domain);  // 0..232; throws std::invalid_argument
};

enum class LinkEmulator { Netem, DelayLine };
const char* toString(LinkEmulator e);

// The tools a run with link conditions needs, found on a $PATH.
struct LinkTools {
  std::string ip, tc, iptables;  // "" where not found
  std::string delay_line;        // mcq_link_delay (the runner's bin folder)
  static LinkTools find(const std::string& path_env, const std::string& bin_dir);
};

// Why a run with link conditions cannot be made here ("" if it can): not
// root, no `ip`, neither `tc` nor `iptables`. Pure: the caller passes its uid.
std::string linkPrerequisiteProblem(unsigned uid, const LinkTools& tools);

// The command lines (pure), each as argv.
using Argv = std::vector<std::string>;
// The namespace, the pair, addresses, MTU 65535 (a UDP datagram is one packet:
// the loss is per datagram, not per IP fragment), routes.
std::vector<Argv> linkSetupCommands(const LinkNames& n, const std::string& ip);
// netem on both ends; "delay 5000ms loss 5%".
std::vector<Argv> netemCommands(const LinkNames& n, const LinkConditions& c, const std::string& ip, const std::string& tc);
// The delay line and the iptables rules that feed it (queue 0 of the namespace).
Argv delayLineCommand(const LinkNames& n, const LinkConditions& c, std::uint64_t seed, const std::string& ip,
                      const std::string& delay_line);
std::vector<Argv> delayLineRules(const LinkNames& n, const std::string& ip, const std::string& iptables);
std::vector<Argv> linkTeardownCommands(const LinkNames& n, const std::string& ip);
// spec run inside the namespace: `ip netns exec NETNS exe args...`.
SpawnSpec insideNamespace(const SpawnSpec& spec, const LinkNames& n, const std::string& ip);

// What crossed the vehicle's end of the pair (its /sys counters).
struct VethCounters {
  std::uint64_t tx_packets = 0, tx_bytes = 0;  // vehicle -> ground
  std::uint64_t rx_packets = 0, rx_bytes = 0;  // ground -> vehicle
};

class GroundLinkNamespace {
 public:
  struct Options {
    int domain = 0;
    LinkConditions conditions;
    LinkTools tools;
    std::uint64_t seed = 1;
    std::string log_path;         // every command's output (logs/link.log)
    std::string delay_line_log;   // mcq_link_delay's (logs/link-delay.log)
    // "" chooses (netem where the kernel has it, else the delay line);
    // "netem" or "delay_line" insists ($MCQ_LINK_EMULATOR).
    std::string emulator;
  };
  // Makes it all; throws ProcessError naming the step that failed (what was
  // made so far is removed again).
  explicit GroundLinkNamespace(const Options& options);
  ~GroundLinkNamespace();
  GroundLinkNamespace(const GroundLinkNamespace&) = delete;
  GroundLinkNamespace& operator=(const GroundLinkNamespace&) = delete;

  const LinkNames& names() const { return names_; }
  LinkEmulator emulator() const { return emulator_; }
  SpawnSpec inside(const SpawnSpec& spec) const { return insideNamespace(spec, names_, options_.tools.ip); }
  VethCounters counters() const;
  // True while the delay line (if that is the emulator) runs.
  bool emulatorRunning();
  // machine.txt lines ("ground_link_...: ..."), counters read now; after
  // remove(), the delay line's own counts too.
  std::string machineText();
  // Stops the delay line, removes the pair and the namespace; idempotent.
  void remove();

 private:
  int run(const Argv& argv, double timeout_s = 30.0) const;
  std::string netemDropped(const Argv& show) const;
  Options options_;
  LinkNames names_;
  LinkEmulator emulator_ = LinkEmulator::Netem;
  std::optional<Child> delay_line_;
  std::optional<VethCounters> final_counters_;
  std::string delay_line_counts_;
  std::string netem_dropped_;
  bool made_ = false;
};

}  // namespace mcq::ground::app
