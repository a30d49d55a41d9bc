// mcq_ground: the ground-station command line.
//   mcq_ground validate PLAN.yaml
//   mcq_ground upload PLAN.yaml [--timeout S]
//   mcq_ground start|pause|resume|home|land|abort [--timeout S]
//   mcq_ground watch [--once] [--timeout S]
//   mcq_ground record --out DIR [--until-end] [--timeout S] [--no-mcap] [--realtime] [--append]
//   mcq_ground view [--port P] [--host H] [--timeout S] [--until-end]
//   mcq_ground map get OUT.bt [--pcd OUT.pcd] [--xyz OUT.xyz] [--timeout S]
//   mcq_ground report RUN_DIR
//   mcq_ground compare [LABEL=]RUN... --out DIR [--title T]
//   mcq_ground coverage RUN_DIR --truth TRUTH.bt [--out DIR] [--free-only] [--z-max Z]
// Exit codes (tool/exit_codes.hpp): 0 ok; 1 a check said no (an invalid plan
// in validate, the flight refused a plan or a command); 2 usage or bad input
// (an unreadable or invalid file named on the command line); 3 a runtime
// failure (no answer in time, the mission did not end in time, a failed
// transfer or write). See docs/ground-station.md.
#include <cctype>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>

#include <CLI/CLI.hpp>

#include "app/ground_client.hpp"
#include "app/map_export.hpp"
#include "app/recorder.hpp"
#include "app/replayer.hpp"
#include "app/viewer.hpp"
#include "app/watcher.hpp"
#include "dds/node.hpp"
#include "plan/plan_yaml.hpp"
#include "report/comparison.hpp"
#include "report/map_coverage.hpp"
#include "report/report.hpp"
#include "tool/cli.hpp"

namespace {

using namespace mcq::ground;
using namespace mcq::ground::app;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

int finish(const Outcome& o) {
  if (!o.message.empty()) std::fprintf(o.exit_code == kExitOk ? stdout : stderr, "%s\n", o.message.c_str());
  return o.exit_code;
}

void printIssues(const PlanError& e) {
  std::fprintf(stderr, "%s: invalid plan\n%s", e.source().c_str(), issueLines(e).c_str());
}

int writeFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mcq_ground: MCQ ground station (plans, commands, telemetry, map, report) over Fast DDS"};
  app.require_subcommand(1);
  app.fallthrough();  // --domain may also follow the subcommand
  int domain = -1;
  std::string keys_dir;
  bool no_security = false;
  app.add_option("--keys", keys_dir, "DDS-Security key folder (default $MCQ_KEYS; make one with ./mcq keys DIR; docs/security.md)");
  app.add_flag("--no-security", no_security, "DDS-Security off, e.g. to measure its cost (default: on unless $MCQ_SECURITY=off)");
  app.add_option("--domain", domain, "DDS domain id (default $MCQ_DOMAIN or 0)")->check(CLI::Range(0, 232));
  // Who the flight's acks and events name; by default "ground-<pid>", unique per
  // process. A scenario run names one ground for the whole run, so that its
  // recorded events do not depend on process ids.
  std::string issuer;
  app.add_option("--issuer", issuer, "name this ground station gives itself in commands (default ground-<pid>)")
      ->check([](const std::string& v) {
        if (v.empty() || v.size() > 64) return std::string("must be 1 to 64 characters");
        for (char c : v)
          if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.')
            return std::string("may hold only letters, digits, '-', '_' and '.'");
        return std::string();
      });

  // The one-way delay of the link to the vehicle (wall time): every wait for
  // an answer that needs a round trip allows for it (docs/ground-link.md).
  double link_delay_s = 0.0;
  app.add_option("--link-delay", link_delay_s,
                 "one-way delay of the link to the vehicle, s: waits for a round trip allow for it (default 0)")
      ->check(CLI::Range(0.0, 30.0));

  std::string send_after;
  app.add_option("--send-after", send_after,
                 "commands and map get: discover the flight now, send only once FILE exists (a runner starting "
                 "this ahead of time; the timeout counts from then)");

  std::string plan_path;
  auto* validate = app.add_subcommand("validate", "check a plan file (no DDS): OK or every issue");
  validate->add_option("plan", plan_path, "plan YAML")->required()->check(CLI::ExistingFile);

  double upload_timeout = 10.0;
  auto* upload = app.add_subcommand("upload", "validate and send a plan, wait for the flight's answer");
  upload->add_option("plan", plan_path, "plan YAML")->required()->check(CLI::ExistingFile);
  upload->add_option("--timeout", upload_timeout, "seconds to wait for the plan ack")->check(CLI::PositiveNumber);

  double cmd_timeout = 5.0;
  double cmd_valid_for = 30.0;
  std::string start_plan_file, start_plan_id;
  std::uint32_t start_plan_version = 1;
  CLI::Option* start_version_opt = nullptr;
  std::vector<std::pair<mcq::mission::CommandKind, CLI::App*>> commands;
  for (auto kind : {mcq::mission::CommandKind::Start, mcq::mission::CommandKind::Pause,
                    mcq::mission::CommandKind::Resume, mcq::mission::CommandKind::Home,
                    mcq::mission::CommandKind::Land, mcq::mission::CommandKind::Abort}) {
    const std::string name = mcq::mission::toString(kind);
    auto* sub = app.add_subcommand(name, "send the '" + name + "' command, wait for its ack");
    sub->add_option("--timeout", cmd_timeout, "seconds to wait for the ack")->check(CLI::PositiveNumber);
    sub->add_option("--valid-for", cmd_valid_for,
                    "mission seconds the command stays valid after the flight's last reported time (default 30)")
        ->check(CLI::Range(0.1, 86400.0));
    if (kind == mcq::mission::CommandKind::Start) {
      // The start names the plan it starts: the flight refuses it for any other.
      auto* file = sub->add_option("--plan", start_plan_file, "the plan it starts (its plan_id and version), a plan YAML")
                       ->check(CLI::ExistingFile);
      auto* id = sub->add_option("--plan-id", start_plan_id, "the plan it starts, by id (with --plan-version)")->excludes(file);
      start_version_opt = sub->add_option("--plan-version", start_plan_version, "that plan's version")->needs(id);
    }
    commands.emplace_back(kind, sub);
  }

  WatchConfig watch_cfg;
  auto* watch = app.add_subcommand("watch", "live mission status line");
  watch->add_flag("--once", watch_cfg.once, "print the first status and exit");
  watch->add_option("--timeout", watch_cfg.timeout_s, "stop after S s (with --once: exit 2 if no status)")
      ->check(CLI::NonNegativeNumber);
  watch->add_option("--width", watch_cfg.width, "line width (default: the terminal's)");
  bool watch_lines = false;
  watch->add_flag("--lines", watch_lines, "one line per update instead of refreshing in place");

  RecorderConfig rec_cfg;
  auto* record = app.add_subcommand("record", "record telemetry and events to DIR/telemetry.csv, events.csv, battery.csv; every topic to DIR/mission.mcap");
  record->add_option("--out", rec_cfg.out_dir, "run directory")->required();
  record->add_flag("--until-end", rec_cfg.until_end, "exit 0 when the mission ended (landed or aborted)");
  record->add_option("--timeout", rec_cfg.timeout_s, "stop after S s (with --until-end: exit 3)")
      ->check(CLI::NonNegativeNumber);
  bool no_mcap = false;
  record->add_flag("--append", rec_cfg.append,
                   "a restarted recorder: append to DIR's files (never truncate) and fill what it missed from the "
                   "flight's store (docs/ground-link.md)");
  record->add_flag("--no-mcap", no_mcap, "do not write DIR/mission.mcap (every topic's samples, docs/mcap.md)");
  record->add_option("--rejoin-after", rec_cfg.rejoin_after_s,
                     "no flight stack matched for S s: join the DDS domain again (default 20; 0: never)")
      ->check(CLI::NonNegativeNumber);
  record->add_flag("--realtime", rec_cfg.realtime,
                   "the simulator runs in real time: read scans best effort (default: lockstep, reliable)");

  ReplayConfig replay_cfg;
  auto* replay = app.add_subcommand("replay", "publish a recorded mission.mcap again over DDS, paced by its mission clock "
                                              "(use a domain of its own; docs/mcap.md)");
  replay->add_option("mcap", replay_cfg.mcap_path, "RUN/mission.mcap")->required()->check(CLI::ExistingFile);
  replay->add_option("--rate", replay_cfg.rate, "mission seconds per wall second (default 1)")
      ->check(CLI::Range(1e-3, 1e6));
  replay->add_option("--wait-for", replay_cfg.wait_for,
                     "a topic whose writer waits for a reader before the first sample (repeatable), e.g. mcq/mission/status");
  replay->add_option("--match-timeout", replay_cfg.match_timeout_s, "s --wait-for waits (default 30)")
      ->check(CLI::PositiveNumber);
  ViewConfig view_cfg;
  auto* view = app.add_subcommand("view", "live view for Foxglove: a Foxglove WebSocket server of the mission (docs/foxglove.md)");
  view->add_option("--port", view_cfg.port, "TCP port (default 8765; 0: any free one, printed)")->check(CLI::Range(0, 65535));
  view->add_option("--host", view_cfg.host, "address to listen on (default 127.0.0.1: this machine only)");
  view->add_option("--timeout", view_cfg.timeout_s, "stop after S s (default: until interrupted)")
      ->check(CLI::NonNegativeNumber);
  view->add_flag("--until-end", view_cfg.until_end, "stop a few seconds after the mission has landed or aborted");
  view->add_option("--rejoin-after", view_cfg.rejoin_after_s,
                   "the simulator or the flight stack not matched for S s: join the DDS domain again (default 20; 0: never)")
      ->check(CLI::NonNegativeNumber);
  view->add_option("--scan-rate", view_cfg.scan_hz, "at most this many scans a wall second to Foxglove (default 5)")
      ->check(CLI::Range(0.1, 100.0));

  std::string bt_out, pcd_out, xyz_out;
  double map_timeout = 30.0;
  auto* map = app.add_subcommand("map", "map operations");
  map->require_subcommand(1);
  map->fallthrough();
  auto* map_get = map->add_subcommand("get", "fetch the onboard map as an OctoMap .bt");
  map_get->add_option("out", bt_out, "output .bt file")->required();
  map_get->add_option("--pcd", pcd_out, "also write the occupied voxel centres as a binary PCD");
  map_get->add_option("--xyz", xyz_out, "also write the occupied voxel centres as 'x y z' text");
  map_get->add_option("--timeout", map_timeout, "seconds to wait for the whole map")->check(CLI::PositiveNumber);

  std::string run_dir;
  auto* report = app.add_subcommand("report", "build RUN_DIR/report.html from the recorded run");
  report->add_option("run_dir", run_dir, "run directory")->required()->check(CLI::ExistingDirectory);

  std::vector<std::string> compare_runs;
  std::string compare_out, compare_title;
  auto* compare = app.add_subcommand(
      "compare", "compare recorded runs (planners, settings, seeds): metrics table and overlaid figures");
  compare->add_option("runs", compare_runs, "run directories or CSV files, each as PATH or LABEL=PATH")
      ->required();
  compare->add_option("--out", compare_out, "output directory (comparison.csv, .md, .html)")->required();
  compare->add_option("--title", compare_title, "title of comparison.html");

  std::string cov_run, cov_truth, cov_out, cov_unknown_csv;
  bool cov_free_only = false;
  double cov_z_max = std::numeric_limits<double>::infinity();
  auto* coverage = app.add_subcommand(
      "coverage", "coverage of the run's map snapshots (else its final map) against the truth, over time");
  coverage->add_option("run_dir", cov_run, "run directory (mcq_scenario's)")->required();
  coverage->add_option("--truth", cov_truth, "truth .bt at the map's resolution (mcq_sim --export-truth)")->required();
  coverage->add_option("--out", cov_out, "output folder for coverage.csv and coverage_summary.txt (default: RUN_DIR)");
  coverage->add_flag("--free-only", cov_free_only, "count the truth's free cells only (default: free and occupied)");
  coverage->add_option("--z-max", cov_z_max, "leave out truth cells above this height, m");
  coverage->add_option("--unknown-csv", cov_unknown_csv,
                       "also write the truth cells the final map does not know (x, y, z, class, the column's lowest "
                       "and highest truth cell) to this CSV");

  mcq::tool::addVersionFlag(app, "mcq_ground");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;

  try {
    mcq::dds::security::setProcessSettings(mcq::dds::security::settingsFromOptions(keys_dir, no_security));
    if (validate->parsed()) {
      try {
        const auto plan = loadPlanYaml(plan_path);
        if (plan.trajectory.empty())
          std::printf("OK: plan '%s' version %u\n", plan.plan_id.c_str(), plan.version);
        else  // a trajectory plan: what its pieces expanded to
          std::printf("OK: plan '%s' version %u, trajectory of %zu points over %.2f s\n", plan.plan_id.c_str(),
                      plan.version, plan.trajectory.size(), plan.trajectory.back().t_s);
        return kExitOk;
      } catch (const PlanError& e) {
        printIssues(e);
        return kExitRejected;
      }
    }
    if (report->parsed()) {
      std::string out_path, error;
      const int rc = buildReport(run_dir, out_path, error);
      if (rc != kReportOk) {
        std::fprintf(stderr, "report failed: %s\n", error.c_str());
        return rc == kReportBadInput ? kExitBadInput : kExitFailed;
      }
      std::printf("%s\n", out_path.c_str());
      return kExitOk;
    }

    if (coverage->parsed()) {
      try {
        CoverageOptions o;
        o.count_occupied = !cov_free_only;
        o.z_max_m = cov_z_max;
        const auto truth = TruthCells::load(cov_truth, o);
        const auto c = computeRunCoverage(cov_run, truth);
        writeRunCoverage(c, cov_out.empty() ? cov_run : cov_out);
        if (!cov_unknown_csv.empty()) {
          std::string last_map = c.final_map;
          if (last_map.empty()) {
            const auto snaps = listMapSnapshots(cov_run + "/flight/map_snapshots");
            if (snaps.empty()) throw std::runtime_error("--unknown-csv: " + cov_run + " has no map.bt and no map snapshot");
            last_map = snaps.back().path;
          }
          const auto unknown = truth.unknownIn(last_map);
          writeUnknownCells(unknown, cov_unknown_csv);
          std::printf("%zu unknown truth cells of %s written to %s\n", unknown.size(), last_map.c_str(),
                      cov_unknown_csv.c_str());
        }
        auto pct = [&c](const std::optional<double>& t) {
          if (!c.from_snapshots) return std::string("n/a (no snapshots)");
          return t ? std::to_string(static_cast<long long>(std::lround(*t))) + " s" : std::string("not reached");
        };
        std::printf("coverage: %zu of %zu truth cells known at the end (%.2f %%), %zu samples from %s; "
                    "90 %%: %s, 95 %%: %s, 99 %%: %s\n",
                    c.rows.empty() ? 0 : c.rows.back().known_truth_cells, c.truth_cells, 100.0 * c.finalFraction(),
                    c.rows.size(), c.from_snapshots ? "snapshots" : "the final map", pct(c.timeTo(0.90)).c_str(),
                    pct(c.timeTo(0.95)).c_str(), pct(c.timeTo(0.99)).c_str());
        for (const auto& n : c.notes) std::printf("note: %s\n", n.c_str());
        return kExitOk;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "coverage failed: %s\n", e.what());
        return kExitBadInput;
      }
    }

    if (compare->parsed()) {
      std::vector<RunSpec> specs;
      try {
        for (const auto& r : compare_runs) specs.push_back(parseRunSpec(r));
        ReportConfig cfg;
        cfg.title = compare_title;
        const auto res = buildComparison(specs, compare_out, cfg);
        std::fputs(metricsMarkdown(res.metrics, {}).c_str(), stdout);
        std::printf("%s\n%s\n", res.csv_path.c_str(), res.markdown_path.c_str());
        if (res.html_path.empty()) {
          std::fprintf(stderr, "compare: tables written, figures not: %s\n", res.figures_error.c_str());
          return kExitFailed;
        }
        std::printf("%s\n", res.html_path.c_str());
        return kExitOk;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "compare failed: %s\n", e.what());
        return kExitBadInput;
      }
    }

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const int domain_id = domain >= 0 ? domain : mcq::dds::domainIdFromEnv(0);

    if (watch->parsed()) {
      watch_cfg.domain_id = domain_id;
      watch_cfg.in_place = !watch_lines && ::isatty(::fileno(stdout));
      return finish(runWatch(watch_cfg, g_stop, stdout));
    }
    if (replay->parsed()) {
      replay_cfg.domain_id = domain_id;
      return finish(runReplay(replay_cfg, g_stop));
    }
    if (view->parsed()) {
      view_cfg.domain_id = domain_id;
      if (view_cfg.rejoin_after_s > 0.0) view_cfg.rejoin_after_s += kRejoinPerDelay * link_delay_s;
      return finish(runView(view_cfg, g_stop, stdout));
    }
    if (record->parsed()) {
      rec_cfg.domain_id = domain_id;
      rec_cfg.mcap = !no_mcap;
      allowForLinkDelay(rec_cfg, link_delay_s);
      return finish(runRecorder(rec_cfg, g_stop));
    }

    ClientConfig client_cfg;
    client_cfg.domain_id = domain_id;
    client_cfg.issuer = issuer;
    client_cfg.link_delay_s = link_delay_s;
    client_cfg.send_after_file = send_after;
    client_cfg.stop = &g_stop;
    if (upload->parsed()) {
      mcq::mission::MissionPlan plan;
      try {
        plan = loadPlanYaml(plan_path);
      } catch (const PlanError& e) {
        printIssues(e);
        return kExitBadInput;
      }
      GroundClient client(client_cfg);
      return finish(client.upload(plan, upload_timeout));
    }
    for (const auto& [kind, sub] : commands) {
      if (!sub->parsed()) continue;
      mcq::mission::PlanRef plan;
      if (kind == mcq::mission::CommandKind::Start) {
        if (!start_plan_file.empty()) {
          try {
            const auto p = loadPlanYaml(start_plan_file);
            plan = {p.plan_id, p.version};
          } catch (const PlanError& e) {
            printIssues(e);
            return kExitRejected;
          }
        } else if (!start_plan_id.empty()) {
          if (!*start_version_opt) {
            std::fprintf(stderr, "mcq_ground: start --plan-id needs --plan-version\n");
            return kExitRejected;
          }
          plan = {start_plan_id, start_plan_version};
        } else {
          std::fprintf(stderr, "mcq_ground: start must name the plan it starts: --plan FILE or --plan-id ID --plan-version N\n");
          return kExitRejected;
        }
      }
      client_cfg.command_valid_for_s = cmd_valid_for;
      GroundClient client(client_cfg);
      return finish(client.command(kind, cmd_timeout, plan));
    }
    if (map_get->parsed()) {
      MapResult result;
      {
        GroundClient client(client_cfg);
        result = client.fetchMap(map_timeout);
      }
      if (result.outcome.exit_code != kExitOk) return finish(result.outcome);
      if (int rc = writeFile(bt_out, result.bytes); rc != kExitOk) return rc;
      std::printf("%s -> %s\n", result.outcome.message.c_str(), bt_out.c_str());
      if (!pcd_out.empty() || !xyz_out.empty()) {
        const auto ex = exportOccupied(bt_out, pcd_out, xyz_out);
        if (!ex.ok) {
          std::fprintf(stderr, "map export failed: %s\n", ex.error.c_str());
          return kExitFailed;
        }
        std::printf("%zu occupied voxels (%.3f m)%s%s%s%s\n", ex.occupied, ex.resolution_m,
                    pcd_out.empty() ? "" : " -> ", pcd_out.c_str(), xyz_out.empty() ? "" : " -> ",
                    xyz_out.c_str());
      }
      return kExitOk;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcq_ground: error: %s\n", e.what());
    return kExitFailed;
  }
  std::fprintf(stderr, "mcq_ground: nothing to do\n");
  return kExitBadInput;
}
