#include "app/link_namespace.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace fs = std::filesystem;

namespace mcq::ground::app {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last line of a file that holds `key`, "" if none.
std::string lastLineWith(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line, found;
  while (std::getline(in, line))
    if (line.find(key) != std::string::npos) found = line;
  return found;
}

std::uint64_t readCounter(const std::string& path) {
  std::ifstream in(path);
  std::uint64_t v = 0;
  in >> v;
  return v;
}

}  // namespace

LinkNames LinkNames::forDomain(int domain) {
  if (domain < 0 || domain > 232) throw std::invalid_argument("link names: domain must be 0..232");
  const std::string d = std::to_string(domain);
  return {"mcq-g" + d, "mcq-vr" + d, "mcq-vg" + d, "10.231." + d + ".1", "10.231." + d + ".2"};
}

const char* toString(LinkEmulator e) {
  switch (e) {
    case LinkEmulator::Netem: return "netem";
    case LinkEmulator::DelayLine: return "delay_line";
  }
  return "?";
}

LinkTools LinkTools::find(const std::string& path_env, const std::string& bin_dir) {
  // ip, tc and iptables live in sbin, which a user's $PATH may lack.
  const std::string path = path_env + ":/usr/sbin:/sbin:/usr/bin:/bin";
  LinkTools t;
  t.ip = findOnPath("ip", path);
  t.tc = findOnPath("tc", path);
  t.iptables = findOnPath("iptables", path);
  t.delay_line = (fs::path(bin_dir) / "mcq_link_delay").string();
  return t;
}

std::string linkPrerequisiteProblem(unsigned uid, const LinkTools& tools) {
  if (uid != 0)
    return "the ground processes of a run with link conditions run in a network namespace of their own, which only "
           "root can make (this is uid " + std::to_string(uid) + ")";
  if (tools.ip.empty()) return "no `ip` on the PATH (Debian package iproute2): it makes the ground's network namespace";
  if (tools.tc.empty() && tools.iptables.empty())
    return "neither `tc` (iproute2: netem delays and drops) nor `iptables` (the delay line's rules) on the PATH";
  return "";
}

std::vector<Argv> linkSetupCommands(const LinkNames& n, const std::string& ip) {
  return {
      {ip, "netns", "add", n.netns},
      {ip, "link", "add", n.vehicle_if, "type", "veth", "peer", "name", n.ground_if, "netns", n.netns},
      {ip, "addr", "add", n.vehicle_ip + "/30", "dev", n.vehicle_if},
      {ip, "link", "set", n.vehicle_if, "mtu", "65535", "up"},
      {ip, "-n", n.netns, "addr", "add", n.ground_ip + "/30", "dev", n.ground_if},
      {ip, "-n", n.netns, "link", "set", n.ground_if, "mtu", "65535", "up"},
      {ip, "-n", n.netns, "link", "set", "lo", "up"},
      // Multicast discovery leaves the namespace by the pair, its only way out.
      {ip, "-n", n.netns, "route", "add", "224.0.0.0/4", "dev", n.ground_if},
  };
}

std::vector<Argv> netemCommands(const LinkNames& n, const LinkConditions& c, const std::string& ip,
                                const std::string& tc) {
  // Room for every packet in flight (netem's default limit is 1000).
  const Argv netem{"root", "netem", "delay", num(c.delay_s * 1000.0) + "ms", "loss", num(c.loss * 100.0) + "%",
                   "limit", "200000"};
  Argv vehicle{tc, "qdisc", "add", "dev", n.vehicle_if};
  Argv ground{ip, "netns", "exec", n.netns, tc, "qdisc", "add", "dev", n.ground_if};
  vehicle.insert(vehicle.end(), netem.begin(), netem.end());
  ground.insert(ground.end(), netem.begin(), netem.end());
  return {vehicle, ground};
}

Argv delayLineCommand(const LinkNames& n, const LinkConditions& c, std::uint64_t seed, const std::string& ip,
                      const std::string& delay_line) {
  return {ip, "netns", "exec", n.netns, delay_line, "--queue", "0", "--delay-s", num(c.delay_s), "--loss", num(c.loss),
          "--seed", std::to_string(seed)};
}

std::vector<Argv> delayLineRules(const LinkNames& n, const std::string& ip, const std::string& iptables) {
  // Both directions at the ground's end: what leaves the namespace by the
  // pair, and what comes in by it.
  return {
      {ip, "netns", "exec", n.netns, iptables, "-w", "-A", "OUTPUT", "-o", n.ground_if, "-j", "NFQUEUE", "--queue-num", "0"},
      {ip, "netns", "exec", n.netns, iptables, "-w", "-A", "INPUT", "-i", n.ground_if, "-j", "NFQUEUE", "--queue-num", "0"},
  };
}

std::vector<Argv> linkTeardownCommands(const LinkNames& n, const std::string& ip) {
  // Deleting one end of the pair deletes both; the namespace's rules and
  // qdiscs go with it.
  return {{ip, "link", "del", n.vehicle_if}, {ip, "netns", "del", n.netns}};
}

SpawnSpec insideNamespace(const SpawnSpec& spec, const LinkNames& n, const std::string& ip) {
  SpawnSpec s = spec;
  s.exe = ip;
  s.args = {"netns", "exec", n.netns, spec.exe};
  s.args.insert(s.args.end(), spec.args.begin(), spec.args.end());
  return s;
}

int GroundLinkNamespace::run(const Argv& argv, double timeout_s) const {
  SpawnSpec s{argv.at(0), Argv(argv.begin() + 1, argv.end()), options_.log_path, {}};
  return runToEnd(s, timeout_s);
}

GroundLinkNamespace::GroundLinkNamespace(const Options& options)
    : options_(options), names_(LinkNames::forDomain(options.domain)) {
  const auto& t = options_.tools;
  auto fail = [&](const std::string& what) {
    const std::string last = lastLineWith(options_.log_path, "");
    remove();
    throw ProcessError("ground link: " + what + (last.empty() ? "" : " (" + last + ")") + "; see " +
                       options_.log_path);
  };
  // A namespace of this domain left by a killed run: no live run has this
  // domain (the runner holds its lock), so it is removed.
  if (fs::exists("/run/netns/" + names_.netns) || fs::exists("/sys/class/net/" + names_.vehicle_if)) {
    std::ofstream(options_.log_path, std::ios::app)
        << "ground link: removing " << names_.netns << " / " << names_.vehicle_if << " left by an earlier run\n";
    for (const auto& c : linkTeardownCommands(names_, t.ip)) run(c);
  }
  made_ = true;
  for (const auto& c : linkSetupCommands(names_, t.ip))
    if (run(c) != 0) fail("cannot make the network namespace: `" + commandLine({c[0], Argv(c.begin() + 1, c.end()), "", {}}) + "` failed");

  const std::string& want = options_.emulator;
  if (want != "" && want != "netem" && want != "delay_line")
    fail("MCQ_LINK_EMULATOR must be netem or delay_line, got '" + want + "'");
  bool netem = false;
  if (want != "delay_line" && !t.tc.empty()) {
    const auto cmds = netemCommands(names_, options_.conditions, t.ip, t.tc);
    netem = run(cmds[0]) == 0;
    if (netem && run(cmds[1]) != 0) fail("tc netem on " + names_.ground_if + " failed");
  }
  if (netem) {
    emulator_ = LinkEmulator::Netem;
    return;
  }
  if (want == "netem")
    fail(t.tc.empty() ? std::string("MCQ_LINK_EMULATOR=netem and no `tc` on the PATH")
                      : "MCQ_LINK_EMULATOR=netem and `tc qdisc add ... netem` failed (a kernel without sch_netem?)");
  if (t.iptables.empty())
    fail("no netem (`tc qdisc add ... netem` failed or no tc) and no `iptables` for the delay line");
  if (::access(t.delay_line.c_str(), X_OK) != 0) fail("no delay line " + t.delay_line + " (build it: ./mcq build)");
  std::ofstream(options_.log_path, std::ios::app)
      << "ground link: no netem here; the delay line (" << t.delay_line << ") holds the packets instead\n";
  emulator_ = LinkEmulator::DelayLine;
  const Argv dl = delayLineCommand(names_, options_.conditions, options_.seed, t.ip, t.delay_line);
  delay_line_.emplace(Child::spawn({dl[0], Argv(dl.begin() + 1, dl.end()), options_.delay_line_log, {}}));
  // It must hold the queue before the rules send packets to it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (readAll(options_.delay_line_log).find("mcq_link_delay: queue 0 bound") == std::string::npos) {
    if (!delay_line_->running() || std::chrono::steady_clock::now() > deadline)
      fail("the delay line did not start: " + lastLineWith(options_.delay_line_log, "mcq_link_delay"));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const auto& c : delayLineRules(names_, t.ip, t.iptables))
    if (run(c) != 0) fail("cannot add the delay line's iptables rules");
}

GroundLinkNamespace::~GroundLinkNamespace() {
  try {
    remove();
  } catch (...) {
    // A destructor does not throw; what failed is in the link log.
  }
}

VethCounters GroundLinkNamespace::counters() const {
  if (final_counters_) return *final_counters_;
  const std::string d = "/sys/class/net/" + names_.vehicle_if + "/statistics/";
  VethCounters c;
  c.tx_packets = readCounter(d + "tx_packets");
  c.tx_bytes = readCounter(d + "tx_bytes");
  c.rx_packets = readCounter(d + "rx_packets");
  c.rx_bytes = readCounter(d + "rx_bytes");
  return c;
}

bool GroundLinkNamespace::emulatorRunning() {
  return emulator_ != LinkEmulator::DelayLine || (delay_line_ && delay_line_->running());
}

std::string GroundLinkNamespace::machineText() {
  const auto c = counters();
  const auto& k = options_.conditions;
  std::ostringstream o;
  o << "ground_link_netns: " << names_.netns << " (ground " << names_.ground_ip << " on " << names_.ground_if
    << ", vehicle " << names_.vehicle_ip << " on " << names_.vehicle_if << ", MTU 65535)\n"
    << "ground_link_conditions: delay " << num(k.delay_s) << " s, loss " << num(k.loss) << ", each way\n"
    << "ground_link_emulator: "
    << (emulator_ == LinkEmulator::Netem ? "netem (tc qdisc on both ends)"
                                         : "delay_line (iptables NFQUEUE in the namespace, mcq_link_delay; no netem here)")
    << "\n"
    << "ground_link_packets_to_ground: " << c.tx_packets << " (" << c.tx_bytes << " bytes)\n"
    << "ground_link_packets_to_vehicle: " << c.rx_packets << " (" << c.rx_bytes << " bytes)\n";
  if (!delay_line_counts_.empty()) o << "ground_link_delay_line: " << delay_line_counts_ << "\n";
  if (!netem_dropped_.empty()) o << "ground_link_netem_dropped: " << netem_dropped_ << "\n";
  return o.str();
}

// netem's drop count of one end (`tc -s qdisc show dev X`: "Sent ... (dropped N, ...").
std::string GroundLinkNamespace::netemDropped(const Argv& show) const {
  const std::string out = options_.log_path + ".qdisc";
  std::error_code ec;
  fs::remove(out, ec);
  runToEnd({show.at(0), Argv(show.begin() + 1, show.end()), out, {}}, 30.0);
  const std::string text = readAll(out);
  fs::remove(out, ec);
  const auto at = text.find("(dropped ");
  if (at == std::string::npos) return "?";
  const auto b = at + 9, e = text.find_first_not_of("0123456789", b);
  return text.substr(b, e - b);
}

void GroundLinkNamespace::remove() {
  if (!made_) return;
  made_ = false;
  final_counters_ = counters();
  if (emulator_ == LinkEmulator::Netem && fs::exists("/sys/class/net/" + names_.vehicle_if)) {
    const auto& t = options_.tools;
    netem_dropped_ = netemDropped({t.tc, "-s", "qdisc", "show", "dev", names_.vehicle_if}) + " to the ground, " +
                     netemDropped({t.ip, "netns", "exec", names_.netns, t.tc, "-s", "qdisc", "show", "dev",
                                   names_.ground_if}) +
                     " to the vehicle";
  }
  if (delay_line_) {
    delay_line_->stop(5.0);
    const std::string last = lastLineWith(options_.delay_line_log, "mcq_link_delay: packets");
    delay_line_counts_ = last.empty() ? "" : last.substr(std::string("mcq_link_delay: ").size());
    delay_line_.reset();
  }
  for (const auto& c : linkTeardownCommands(names_, options_.tools.ip)) run(c);
}

}  // namespace mcq::ground::app
