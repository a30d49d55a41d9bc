// mcq_lockstep_rtt: the lockstep handshake's round trip between two processes
// over the project's node layer, with DDS-Security as the processes have it
// (on unless --no-security; the key folder from --keys or $MCQ_KEYS). The
// "sim" side (this process) writes SimClock{step k} on mcq/sim/clock, the
// "flight" side (a child process of the same program) answers
// ActuatorCommand{step k} on mcq/actuators/command: the same topics, QoS
// profiles (mcq.control) and identities as a mission. Prints the median, p95
// and mean round trip and the round trips per second (docs/performance.md).
//
//   mcq_lockstep_rtt [--no-security] [--keys DIR] [--rounds N] [--domain D]
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dds/domain_lock.hpp"
#include "dds/node.hpp"

extern char** environ;

namespace {

namespace topics = mcq::dds::topics;
namespace sec = mcq::dds::security;
using mcq::dds::Node;
using mcq::dds::topology::Process;
using Clock = std::chrono::steady_clock;
pid_t g_child = 0;  // the answering process, stopped if the measurement fails

int answer(int domain) {
  Node node("rtt-flight", domain, Process::Flight);
  auto clock_r = node.reader(topics::kClock);
  auto cmd_w = node.writer(topics::kActuators);
  mcq::msg::SimClock tick;
  mcq::msg::ActuatorCommand cmd;
  const pid_t parent = ::getppid();
  for (;;) {
    node.wait(std::chrono::milliseconds(1000));
    if (::getppid() != parent) return 1;  // the measuring side is gone
    while (clock_r.take(tick)) {
      if (!tick.running()) {
        cmd_w.waitForAcknowledgments(std::chrono::milliseconds(1000));
        return 0;
      }
      cmd.step(tick.step());
      cmd.stamp(tick.stamp());
      cmd_w.write(cmd);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mcq_lockstep_rtt: lockstep round trip (SimClock -> ActuatorCommand) between two processes"};
  std::string keys_dir;
  bool no_security = false, answer_side = false;
  int rounds = 20000, domain = -1;
  app.add_option("--keys", keys_dir, "DDS-Security key folder (default $MCQ_KEYS)");
  app.add_flag("--no-security", no_security, "DDS-Security off");
  app.add_option("--rounds", rounds, "round trips measured (after 1000 of warm-up)")->check(CLI::Range(100, 10000000));
  app.add_option("--domain", domain, "DDS domain (default: a free one of 1..232)")->check(CLI::Range(0, 232));
  app.add_flag("--answer", answer_side, "internal: the flight side");
  CLI11_PARSE(app, argc, argv);
  try {
    const sec::Settings s = sec::settingsFromOptions(keys_dir, no_security);
    sec::setProcessSettings(s);
    if (answer_side) return answer(domain);

    std::optional<mcq::dds::DomainLock> lock;
    if (domain < 0) {
      lock = mcq::dds::DomainLock::reserve(1, 232);
      if (!lock) throw std::runtime_error("no free DDS domain: pass --domain");
      domain = lock->domain();
    }
    Node node("rtt-sim", domain, Process::Sim);
    auto clock_w = node.writer(topics::kClock);
    auto cmd_r = node.reader(topics::kActuators);

    // The flight side: this program again, with the same settings.
    std::vector<std::string> args{"/proc/self/exe", "--answer", "--domain", std::to_string(domain)};
    if (!s.enabled) args.push_back("--no-security");
    else args.insert(args.end(), {"--keys", std::filesystem::absolute(s.keys_dir).string()});
    std::vector<char*> argv_c;
    for (auto& a : args) argv_c.push_back(a.data());
    argv_c.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv_c.data(), environ) != 0)
      throw std::runtime_error("cannot start the answering process");
    g_child = pid;

    const auto spawned = Clock::now();
    const auto match_deadline = spawned + std::chrono::seconds(60);
    while ((clock_w.matched() == 0 || cmd_r.matched() == 0) && Clock::now() < match_deadline)
      node.wait(std::chrono::milliseconds(50));
    if (clock_w.matched() == 0 || cmd_r.matched() == 0) throw std::runtime_error("the answering process never matched");

    mcq::msg::SimClock tick;
    tick.dt_ns(5000000);
    tick.lockstep(true);
    tick.running(true);
    mcq::msg::ActuatorCommand cmd;
    // Discovery is not symmetric: our writer may match before the other
    // side's reader has matched it, and a volatile sample written then is
    // lost. Step 0 is offered again until it is answered.
    bool answered = false;
    while (!answered && Clock::now() < match_deadline) {
      tick.step(0);
      tick.stamp().t_ns(0);
      clock_w.write(tick);
      node.wait(std::chrono::milliseconds(100));
      while (cmd_r.take(cmd)) answered = answered || cmd.step() == 0;
    }
    if (!answered) throw std::runtime_error("the answering process never answered step 0");
    const double first_answer_ms = std::chrono::duration<double, std::milli>(Clock::now() - spawned).count();
    std::vector<double> rtt_us;
    rtt_us.reserve(static_cast<std::size_t>(rounds));
    const int warmup = 1000;
    const auto t_start = Clock::now();
    Clock::time_point t_measured{};
    for (int k = 1; k <= warmup + rounds; ++k) {
      if (k == warmup + 1) t_measured = Clock::now();
      tick.step(static_cast<unsigned long long>(k));
      tick.stamp().t_ns(static_cast<long long>(k) * 5000000LL);
      const auto t0 = Clock::now();
      clock_w.write(tick);
      bool got = false;
      while (!got) {
        if (!node.wait(std::chrono::milliseconds(5000))) throw std::runtime_error("no answer within 5 s at step " + std::to_string(k));
        while (cmd_r.take(cmd))
          if (cmd.step() == static_cast<unsigned long long>(k)) got = true;
      }
      if (k > warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    const double total_s = std::chrono::duration<double>(Clock::now() - t_measured).count();
    (void)t_start;
    tick.running(false);
    clock_w.write(tick);
    clock_w.waitForAcknowledgments(std::chrono::milliseconds(2000));
    int status = 0;
    ::waitpid(pid, &status, 0);

    std::vector<double> sorted = rtt_us;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0.0;
    for (double v : rtt_us) mean += v;
    mean /= static_cast<double>(rtt_us.size());
    std::printf("security %s: first answer %.0f ms after the start of the other process; %d round trips, median %.1f us, "
                "p95 %.1f us, mean %.1f us, %.0f round trips/s\n",
                s.enabled ? "on" : "off", first_answer_ms, rounds, sorted[sorted.size() / 2],
                sorted[sorted.size() * 95 / 100], mean, static_cast<double>(rounds) / total_s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcq_lockstep_rtt: error: %s\n", e.what());
    if (g_child > 0) {
      ::kill(g_child, SIGTERM);
      ::waitpid(g_child, nullptr, 0);
    }
    return 1;
  }
}
