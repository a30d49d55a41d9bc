// The lockstep handshake alone, between two processes over Fast DDS: the
// simulator's side publishes SimClock{step=k} and waits for the
// ActuatorCommand{step=k} that answers it; a child process plays the flight
// and answers every step at once. Same topics, types and QoS (mcq.control)
// as the real processes, shared-memory transport as on one host. One
// iteration is one round trip (docs/performance.md, "Lockstep round trip").
//   bench_lockstep [--benchmark_min_time=2]
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <benchmark/benchmark.h>

#include "dds/domain_lock.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"
#include "mcq_simPubSubTypes.h"

namespace {

namespace topics = mcq::dds::topics;
int g_domain = 0;

// The flight's side: answer each clock sample with a command for its step,
// until the clock says it stopped.
int echo(int domain) {
  mcq::dds::Node node("bench_lockstep_flight", domain);
  auto clock_r = node.reader(topics::kClock);
  auto command_w = node.writer(topics::kActuators);
  mcq::msg::SimClock tick;
  mcq::msg::ActuatorCommand cmd;
  for (;;) {
    node.wait(std::chrono::milliseconds(100));
    while (clock_r.take(tick)) {
      if (!tick.running()) return 0;
      cmd.step(tick.step());
      command_w.write(cmd);
    }
  }
}

struct Simulator {
  mcq::dds::Node node{"bench_lockstep_sim", g_domain};
  mcq::dds::Writer<mcq::msg::SimClock> clock_w{node.writer(topics::kClock)};
  mcq::dds::Reader<mcq::msg::ActuatorCommand> command_r{node.reader(topics::kActuators)};
  mcq::msg::SimClock tick;
  mcq::msg::ActuatorCommand cmd;
  std::uint64_t step = 0;

  // One round trip; false if no answer within 5 s.
  bool roundTrip() {
    tick.step(++step);
    tick.running(true);
    clock_w.write(tick);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < deadline) {
      while (command_r.take(cmd))
        if (cmd.step() == step) return true;
      node.wait(std::chrono::milliseconds(100));
    }
    return false;
  }
};

Simulator* g_sim = nullptr;

void BM_LockstepRoundTrip(benchmark::State& state) {
  for (auto _ : state) {
    if (!g_sim->roundTrip()) {
      state.SkipWithError("no answer within 5 s");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["round_trips_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                           benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LockstepRoundTrip)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  auto lock = mcq::dds::DomainLock::reserve(1, 199);
  if (!lock) {
    std::fprintf(stderr, "bench_lockstep: no free DDS domain\n");
    return 3;
  }
  g_domain = lock->domain();
  // Fork before any DDS entity exists in this process.
  const pid_t child = ::fork();
  if (child < 0) return 3;
  if (child == 0) ::_exit(echo(g_domain));

  int rc = 0;
  {
    Simulator sim;
    g_sim = &sim;
    // Discovery first: the first answer proves both ends are matched.
    bool up = false;
    for (int i = 0; i < 6 && !up; ++i) up = sim.roundTrip();
    if (!up) {
      std::fprintf(stderr, "bench_lockstep: the echo process never answered\n");
      rc = 3;
    } else {
      benchmark::Initialize(&argc, argv);
      benchmark::RunSpecifiedBenchmarks();
      benchmark::Shutdown();
    }
    sim.tick.running(false);
    sim.clock_w.write(sim.tick);
    sim.clock_w.waitForAcknowledgments(std::chrono::milliseconds(2000));
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return rc;
}
