// mcq_flight: the onboard flight stack process.
//   mcq_flight [--log-dir DIR] [--domain N] [--clock sim|system] [--map-resolution M] [--max-range M]
#include <csignal>
#include <cstdio>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "app/flight_node.hpp"
#include "dds/node.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mcq_flight: MCQ onboard flight stack (mapping, frontiers, D*+, APF, NMPC) over Fast DDS"};
  std::string log_dir, log_file;
  int domain = -1;
  double resolution = 0.2, max_range = 30.0, latency = 0.1, nmpc_cap_s = 0.02;
  app.add_option("--log-dir", log_dir, "mission log folder (flight_log.csv, events.csv, map.bt, summary.txt)");
  app.add_option("--log-file", log_file, "also write the process log to this file");
  app.add_option("--domain", domain, "DDS domain id (default $MCQ_DOMAIN or 0)")->check(CLI::Range(0, 232));
  app.add_option("--map-resolution", resolution, "OctoMap resolution, m")->check(CLI::Range(0.05, 2.0));
  app.add_option("--max-range", max_range, "sensor range R used for mapping, m")->check(CLI::Range(1.0, 200.0));
  app.add_option("--latency", latency, "exploration result latency after a scan, s")->check(CLI::Range(0.01, 2.0));
  std::string clock_name = "sim";
  app.add_option("--clock", clock_name,
                 "time source: sim (the simulator's clock topic, lockstep or real time) or system "
                 "(the flight computer's monotonic clock, which the vehicle's estimator stamps with)")
      ->check(CLI::IsMember({"sim", "system"}));
  app.add_option("--nmpc-time-cap", nmpc_cap_s, "real time: cap on one NMPC solve, s (0 = none)")
      ->check(CLI::Range(0.0, 0.05));
  CLI11_PARSE(app, argc, argv);

  try {
    auto logger = spdlog::stderr_color_mt("flight");
    if (!log_file.empty())
      logger->sinks().push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file, true));
    logger->flush_on(spdlog::level::info);
    spdlog::set_default_logger(logger);

    mcq::flight::FlightNodeConfig cfg;
    cfg.domain_id = domain >= 0 ? domain : mcq::dds::domainIdFromEnv(0);
    cfg.log_dir = log_dir;
    cfg.exploration_latency_s = latency;

    mcq::autonomy::FlightStackConfig stack;
    std::shared_ptr<mcq::flight::Clock> clock = mcq::flight::makeClock(*mcq::flight::clockSourceFromName(clock_name));
    // The NMPC's time cap (best iterate returned, event counted) reads wall
    // time when the clock is paced only: in lockstep a wall-clock cap would
    // make the run depend on the machine's load, so the cap clock reads 0.
    stack.controller.nmpc.max_solve_time_s = nmpc_cap_s;
    stack.controller.nmpc.now_s = [clock] { return clock->capClock_s(); };
    mcq::autonomy::ExplorationPipelineConfig pipeline;
    pipeline.mapper.resolution_m = resolution;
    pipeline.mapper.max_range_m = max_range;
    // View points sit at the edge of the known space, often within a vehicle
    // radius of a wall: look for a traversable cell a little farther.
    pipeline.planner.snap_radius_m = 2.0;
    // Bounded work per scan: a frontier whose search needs more is set aside
    // (inaccessible until the map around it changes) instead of stalling the
    // pipeline.
    pipeline.planner.max_expansions = 150000;
    // Clearance the planner keeps: the vehicle's bounding sphere (rotor tips,
    // 1.0 m, docs/vehicle.md) plus half a planning cell, since the cost
    // layer's clearance is exact only to that (docs/planner.md, Limits). With
    // the bare 1.0 m the demo's path past the boulder it starts on came 0.995 m
    // from it; the APF does not see a boulder that close below the vehicle
    // (the lidar's +-15 deg).
    pipeline.planner.cost.vehicle_radius_m = 1.2;

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    mcq::flight::FlightNode node(cfg, clock, stack, pipeline);
    return node.run(g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcq_flight: error: %s\n", e.what());
    return 1;
  }
}
