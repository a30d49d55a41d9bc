#include "plan/scenario_yaml.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include "dynamics/vehicle_params.hpp"
#include "faults/fault_yaml.hpp"
#include "mission/command.hpp"
#include "plan/plan_yaml.hpp"
#include "plan/path_resolve.hpp"
#include "plan/yaml_fields.hpp"

namespace mcq::ground {

namespace fs = std::filesystem;

Scenario parseScenarioYaml(const std::string& text, const std::string& scenario_dir,
                           const ScenarioLoadOptions& options, const std::string& source) {
  detail::Report report;
  Scenario s;
  auto line = [&](const char* f) {
    const auto it = report.lines.find(f);
    return it == report.lines.end() ? -1 : it->second;
  };
  try {
    const auto root = detail::parseDocument(text, report);
    if (root) {
      detail::MapReader top(*root, "", report);
      top.text("name", s.name, true);
      top.text("world", s.world, true);
      top.text("plan", s.plan, true);
      top.text("flight_config", s.flight_config);
      top.text("vehicle", s.vehicle);
      top.number("map_snapshot_every_s", s.map_snapshot_every_s);
      long long seed = static_cast<long long>(s.seed);
      top.integer("seed", seed, 0, std::numeric_limits<long long>::max());
      s.seed = static_cast<std::uint64_t>(seed);
      top.boolean("lockstep", s.lockstep);
      top.number("wall_time_limit_s", s.wall_time_limit_s);
      top.number("sim_time_limit_s", s.sim_time_limit_s);
      if (top.accept("faults")) {
        // The simulator's own parser: the same errors here as mcq_sim would give.
        try {
          const auto faults = sim::parseFaultsYaml(text, source);
          s.fault_count = faults.faults().size();
          s.faults_file = source;
        } catch (const sim::FaultError& e) {
          report.add("faults", e.what(), line("faults"));
        }
      }
      if (auto gl = top.child("ground_link")) {
        auto& cond = s.ground_link;
        gl->number("delay_s", cond.delay_s);
        gl->number("loss", cond.loss);
        if (!std::isfinite(cond.delay_s) || cond.delay_s < 0.0 || cond.delay_s > LinkConditions::kMaxDelay_s)
          report.add("ground_link.delay_s",
                     "must be a number of seconds from 0 to 30 (one way, wall time), got " + std::to_string(cond.delay_s),
                     line("ground_link.delay_s"));
        if (!std::isfinite(cond.loss) || cond.loss < 0.0 || cond.loss > LinkConditions::kMaxLoss)
          report.add("ground_link.loss",
                     "must be a fraction from 0 to 0.5 of the packets (0.05 is 5 %), got " + std::to_string(cond.loss),
                     line("ground_link.loss"));
        if (!gl->has("delay_s") && !gl->has("loss") && !gl->has("outages"))
          report.add("ground_link", "names nothing (delay_s, loss, outages)", gl->line());
        for (auto& o : gl->children("outages")) {
          LinkOutage c;
          o.number("at_s", c.at_s, true);
          o.number("for_s", c.for_s, true);
          if (!std::isfinite(c.at_s) || c.at_s < 0.0)
            report.add("ground_link.outages.at_s", "must be a finite number >= 0 s", o.line());
          if (!std::isfinite(c.for_s) || c.for_s <= 0.0)
            report.add("ground_link.outages.for_s", "must be a finite number > 0 s", o.line());
          o.finish();
          s.ground_link_outages.push_back(c);
        }
        gl->finish();
      }
      if (auto fr = top.child("flight_restart")) {
        FlightRestart r;
        fr->number("at_s", r.at_s, true);
        fr->number("down_s", r.down_s, true);
        if (!std::isfinite(r.at_s) || r.at_s < 0.0)
          report.add("flight_restart.at_s", "must be a finite number >= 0 s of mission time", line("flight_restart.at_s"));
        if (!std::isfinite(r.down_s) || r.down_s < 0.0 || r.down_s > 600.0)
          report.add("flight_restart.down_s", "must be a finite number in [0, 600] s of wall time",
                     line("flight_restart.down_s"));
        fr->finish();
        s.flight_restart = r;
      }
      if (auto ex = top.child("expect")) {
        auto& x = s.expect;
        auto opt_number = [&](const char* k, std::optional<double>& out) {
          if (!ex->has(k)) return;
          double v = 0.0;
          ex->number(k, v);
          out = v;
        };
        auto opt_count = [&](const char* k, std::optional<long long>& out) {
          if (!ex->has(k)) return;
          long long v = 0;
          ex->integer(k, v, 0, 1000000000);
          out = v;
        };
        if (ex->has("outcome")) {
          std::string v;
          ex->text("outcome", v);
          x.outcome = v;
        }
        opt_number("min_explored_m3", x.min_explored_m3);
        opt_count("max_collisions", x.max_collisions);
        opt_count("min_repositions", x.min_repositions);
        opt_count("max_repositions", x.max_repositions);
        opt_number("max_mission_time_s", x.max_mission_time_s);
        opt_number("min_final_soc", x.min_final_soc);
        opt_number("max_final_distance_from_base_m", x.max_final_distance_from_base_m);
        ex->texts("phases", x.phases);
        ex->texts("events", x.events);
        ex->texts("absent_events", x.absent_events);
        ex->texts("event_texts", x.event_texts);
        ex->finish();
        if (!x.any()) report.add("expect", "names no check (outcome, min_explored_m3, ...)", ex->line());
        auto known_phase = [&](const std::string& f, const std::string& v) {
          if (!mission::parsePhase(v))
            report.add(f, "unknown phase '" + v + "' (idle, takeoff, exploring, ..., landed, aborted)", line(f.c_str()));
        };
        if (x.outcome) known_phase("expect.outcome", *x.outcome);
        for (const auto& p : x.phases) known_phase("expect.phases", p);
        if (x.min_final_soc && (*x.min_final_soc < 0.0 || *x.min_final_soc > 1.0))
          report.add("expect.min_final_soc", "must be in [0, 1]", line("expect.min_final_soc"));
      }
      top.finish();
    }
  } catch (const std::exception& e) {
    report.add("yaml", std::string("cannot read document: ") + e.what(), -1);
  }
  if (report.issues.empty()) {
    if (s.name.empty()) report.add("name", "must not be empty", line("name"));
    if (s.world.empty()) report.add("world", "must not be empty", line("world"));
    if (s.plan.empty()) report.add("plan", "must not be empty", line("plan"));
    for (const char* f : {"wall_time_limit_s", "sim_time_limit_s"}) {
      const double v = std::string(f) == "wall_time_limit_s" ? s.wall_time_limit_s
                                                             : s.sim_time_limit_s;
      if (!std::isfinite(v) || v <= 0.0)
        report.add(f, "must be a finite number > 0 s, got " + std::to_string(v), line(f));
    }
    if (s.flight_restart && std::isfinite(s.flight_restart->at_s) && s.flight_restart->at_s >= s.sim_time_limit_s)
      report.add("flight_restart.at_s",
                 "must be before sim_time_limit_s (" + std::to_string(s.sim_time_limit_s) + " s), got " +
                     std::to_string(s.flight_restart->at_s),
                 line("flight_restart.at_s"));
    if (!std::isfinite(s.map_snapshot_every_s) || s.map_snapshot_every_s < 0.0 ||
        (s.map_snapshot_every_s > 0.0 && s.map_snapshot_every_s < 1.0) || s.map_snapshot_every_s > 3600.0)
      report.add("map_snapshot_every_s",
                 "must be 0 (off) or 1 to 3600 s of mission time, got " + std::to_string(s.map_snapshot_every_s),
                 line("map_snapshot_every_s"));
    const std::string root = detail::findRepoRoot(scenario_dir, options.repo_root);
    s.world = detail::resolvePath("world", s.world, scenario_dir, root, options.require_files, report);
    s.plan = detail::resolvePath("plan", s.plan, scenario_dir, root, options.require_files, report);
    if (!s.flight_config.empty())
      s.flight_config =
          detail::resolvePath("flight_config", s.flight_config, scenario_dir, root, options.require_files, report);
    if (!s.vehicle.empty()) {
      const std::size_t before = report.issues.size();
      s.vehicle = detail::resolvePath("vehicle", s.vehicle, scenario_dir, root, options.require_files, report);
      if (report.issues.size() == before && options.require_files) {
        // The simulator's own parser: the same file:line errors here as mcq_sim would give.
        try {
          (void)dynamics::VehicleParams::fromYaml(s.vehicle);
        } catch (const dynamics::ParamsError& e) {
          report.add("vehicle", e.what(), line("vehicle"));
        }
      }
    }
  }
  if (!report.issues.empty()) throw ScenarioError(source, std::move(report.issues));
  return s;
}

Scenario loadScenarioYaml(const std::string& path, const ScenarioLoadOptions& options) {
  detail::Report report;
  const auto text = detail::readSmallFile(path, report);
  if (!text) throw ScenarioError(path, std::move(report.issues));
  return parseScenarioYaml(*text, fs::path(path).parent_path().string(), options, path);
}

mission::MissionPlan loadScenarioPlan(const Scenario& scenario) {
  return loadPlanYaml(scenario.plan);
}

}  // namespace mcq::ground
