// NMPC solve time: PANOC (mcq_control) vs Ipopt (reference, multiple shooting, exact
// sparse Hessian) at N = 40 on the problems of a closed-loop flight recorded with
// mcq_dynamics: take-off to 2 m, 5 m step, figure-eight (lemniscate), landing.
//
// Each benchmark iteration solves the next problem of the sequence in flight order,
// warm-started from the previous solution exactly as in flight; per-solve times go to
// the counters median_us / p99_us / max_us, iterations to it_median / it_p99.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <vector>

#include "control/flight_controller.hpp"
#include "ipopt_reference.hpp"
#include "sim_harness.hpp"

using namespace mcq::control;
using namespace mcq::control::testing_support;

namespace {

struct Recorded {
  NmpcState x0;
  std::vector<NmpcState> refs;  // per-step reference, as the flight controller built it
  NmpcInput u_prev;
};

const std::vector<Recorded>& flightProblems() {
  static const std::vector<Recorded> problems = [] {
    std::vector<Recorded> out;
    mcq::dynamics::VehicleSimulator::Config sc;
    mcq::dynamics::VehicleSimulator sim(sc);
    sim.reset(hoverState(Eigen::Vector3d::Zero(), sc.vehicle));
    sim.setSupportHeight(0.0);
    FlightControllerConfig cfg = makeFlightControllerConfig(vehicleFromSim(sc.vehicle));
    cfg.max_speed_m_s = 1.5;
    FlightController fc(cfg);
    const double w = 2.0 * M_PI / 30.0;
    double t = 0.0;
    long solves = 0;
    for (int i = 0; i < static_cast<int>(75.0 / 0.005); ++i, t += 0.005) {
      FlightController::Input in;
      const auto& s = sim.state();
      in.t_s = t;
      in.p_W = s.p_W;
      in.v_W = s.v_W;
      in.q_WB = s.q_WB;
      in.w_B = s.w_B;
      if (t < 10) {
        in.p_ref_W = Eigen::Vector3d(0, 0, 2);  // take-off
      } else if (t < 22) {
        in.p_ref_W = Eigen::Vector3d(5, 0, 2);  // 5 m step
      } else if (t < 64) {                        // figure eight around (5, 0, 2)
        const double tt = t - 22;
        in.p_ref_W = Eigen::Vector3d(5 + 3 * std::sin(w * tt), 1.5 * std::sin(2 * w * tt), 2);
        in.v_ref_W = Eigen::Vector3d(3 * w * std::cos(w * tt), 3 * w * std::cos(2 * w * tt), 0);
        in.yaw_ref_rad = std::atan2(in.v_ref_W.y(), in.v_ref_W.x());
      } else {
        in.p_ref_W = Eigen::Vector3d(5, 0, -0.3);  // landing
      }
      const auto cmd = fc.update(in);
      if (fc.nmpcStatistics().solves != solves) {
        solves = fc.nmpcStatistics().solves;
        const NmpcProblem& p = fc.nmpc().problem();
        out.push_back({p.x0(), p.referenceTrajectory(), p.uPrev()});
      }
      sim.setRotorCommand(cmd);
      sim.step(0.005);
      if (t > 64 && sim.landed()) break;  // touchdown ends the flight (motors off)
    }
    return out;
  }();
  return problems;
}

// Thread CPU time: on this shared 2-core machine wall time includes time the solver
// thread was descheduled; both are reported.
double threadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

void report(benchmark::State& state, const std::vector<double>& us, const std::vector<double>& cpu,
            const std::vector<double>& its) {
  if (us.empty()) return;
  state.counters["median_us"] = percentile(us, 0.5);
  state.counters["p99_us"] = percentile(us, 0.99);
  state.counters["max_us"] = percentile(us, 1.0);
  state.counters["cpu_median_us"] = percentile(cpu, 0.5);
  state.counters["cpu_p99_us"] = percentile(cpu, 0.99);
  state.counters["it_median"] = percentile(its, 0.5);
  state.counters["it_p99"] = percentile(its, 0.99);
  state.counters["problems"] = static_cast<double>(flightProblems().size());
}

void BM_PanocFlightSequence(benchmark::State& state) {
  const auto& probs = flightProblems();
  NmpcConfig cfg = makeFlightControllerConfig(
                       vehicleFromSim(mcq::dynamics::VehicleParams::marsBaseline()))
                       .nmpc;
  cfg.model.horizon = static_cast<int>(state.range(0));
  Nmpc nmpc(cfg);
  std::vector<double> us, cpu, its;
  std::vector<NmpcState> refs(static_cast<size_t>(cfg.model.horizon) + 1);
  size_t i = 0;
  for (auto _ : state) {
    const Recorded& r = probs[i];
    std::copy_n(r.refs.begin(), refs.size(), refs.begin());  // first N + 1 steps
    const double c0 = threadCpuUs();
    const auto t0 = std::chrono::steady_clock::now();
    const NmpcResult res = nmpc.solve(r.x0, refs, r.u_prev);
    const auto t1 = std::chrono::steady_clock::now();
    cpu.push_back(threadCpuUs() - c0);
    benchmark::DoNotOptimize(res.u0);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    its.push_back(res.inner_iterations);
    if (++i == probs.size()) {
      i = 0;
      nmpc.resetWarmStart();
    }
  }
  report(state, us, cpu, its);
}
BENCHMARK(BM_PanocFlightSequence)->Arg(40)->Arg(20)->Iterations(1400)->Unit(benchmark::kMicrosecond);

void BM_IpoptFlightSequence(benchmark::State& state) {
  const auto& probs = flightProblems();
  NmpcConfig cfg = makeFlightControllerConfig(
                       vehicleFromSim(mcq::dynamics::VehicleParams::marsBaseline()))
                       .nmpc;
  NmpcProblem p(cfg.model, cfg.weights, cfg.bounds);
  std::vector<double> us, cpu, its;
  Eigen::VectorXd warm;
  size_t i = 0;
  for (auto _ : state) {
    const Recorded& r = probs[i];
    p.setData(r.x0, r.refs, r.u_prev);
    const double c0 = threadCpuUs();
    const auto t0 = std::chrono::steady_clock::now();
    const reference::IpoptResult res = reference::solveWithIpopt(p, warm, 1e-8);
    const auto t1 = std::chrono::steady_clock::now();
    cpu.push_back(threadCpuUs() - c0);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    its.push_back(res.iterations);
    // Warm start (primal only) from the shifted previous solution, as for PANOC.
    warm = res.z;
    for (int k = 0; k + 1 < cfg.model.horizon; ++k) warm.segment<3>(3 * k) = warm.segment<3>(3 * (k + 1));
    i = (i + 1) % probs.size();
  }
  report(state, us, cpu, its);
}
BENCHMARK(BM_IpoptFlightSequence)->Iterations(300)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
