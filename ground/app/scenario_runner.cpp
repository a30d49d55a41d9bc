#include "app/scenario_runner.hpp"

#include "report/expectations.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "app/container_spec.hpp"
#include "app/link_namespace.hpp"
#include "dds/domain_lock.hpp"
#include "dds/topology.hpp"
#include "dds/transport_env.hpp"
#include "security/security.hpp"
#include "mission/validate.hpp"
#include "plan/plan_yaml.hpp"
#include "app/process.hpp"
#include "app/run_progress.hpp"
#include "report/expectations.hpp"
#include "report/run_files.hpp"
#include "tool/exit_codes.hpp"
#include "tool/version.hpp"

namespace fs = std::filesystem;

namespace mcq::ground::app {

namespace {
}  // namespace

RunLayout RunLayout::at(const std::string& root) {
  RunLayout l;
  const fs::path r(root);
  auto p = [&](const fs::path& rel) { return (r / rel).string(); };
  l.root = root;
  l.map_bt = p("map.bt");
  l.map_pcd = p("map.pcd");
  l.map_xyz = p(kMapXyz);
  l.telemetry_csv = p(kTelemetryCsv);
  l.events_csv = p(kEventsCsv);
  l.report_html = p(kReportHtml);
  l.summary_txt = p("summary.txt");
  l.machine_txt = p("machine.txt");
  l.verdict_txt = p("verdict.txt");
  l.logs_dir = p("logs");
  l.sim_log = p("logs/sim.log");
  l.sim_console_log = p("logs/sim.console.log");
  l.flight_log = p("logs/flight.log");
  l.ground_log = p("logs/ground.log");
  l.sim_dir = p("sim");
  l.flight_dir = p("flight");
  l.inputs_dir = p("inputs");
  return l;
}

void RunLayout::create() const {
  for (const auto& d : {root, logs_dir, sim_dir, flight_dir, inputs_dir}) {
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec) throw std::runtime_error("cannot create run folder " + d + ": " + ec.message());
  }
}

Scenario applyOverrides(Scenario s, const ScenarioOptions& o) {
  if (!o.world_override.empty()) {
    if (!fs::is_regular_file(o.world_override))
      throw tool::BadInputError("--world: no such file: " + o.world_override);
    s.world = fs::absolute(o.world_override).string();
  }
  if (!o.flight_config_override.empty()) {
    if (!fs::is_regular_file(o.flight_config_override))
      throw tool::BadInputError("--flight-config: no such file: " + o.flight_config_override);
    s.flight_config = fs::absolute(o.flight_config_override).string();
  }
  if (o.seed) s.seed = *o.seed;
  if (!o.strategy.empty() && !mission::knownStrategy(o.strategy))
    throw tool::BadInputError(std::string("--strategy: must be ") + mission::kStrategyIncremental + ", " +
                             mission::kStrategyNearest + " or " + mission::kStrategyGraph + ", got '" + o.strategy + "'");
  if (o.time_budget_s && !(std::isfinite(*o.time_budget_s) && *o.time_budget_s > 0.0 &&
                           *o.time_budget_s <= mission::kMaxTimeBudget_s))
    throw tool::BadInputError("--time-budget must be in (0, " + std::to_string(static_cast<int>(mission::kMaxTimeBudget_s)) +
                              "] s");
  if (o.wall_limit_s) {
    if (!std::isfinite(*o.wall_limit_s) || *o.wall_limit_s <= 0.0)
      throw tool::BadInputError("--wall-limit must be a positive number of seconds");
    s.wall_time_limit_s = *o.wall_limit_s;
  }
  return s;
}


std::string defaultRunDir(const std::string& base, const std::string& name, std::int64_t unix_time_s) {
  std::time_t t = static_cast<std::time_t>(unix_time_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
  std::string safe = name.empty() ? "scenario" : name;
  for (auto& c : safe)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  return (fs::path(base) / "runs" / (safe + "-" + stamp)).string();
}

std::string selfBinDir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return ".";
  return exe.parent_path().string();
}

std::string lastPhase(const std::string& telemetry_csv) {
  std::ifstream in(telemetry_csv);
  std::string line, last;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }
    if (!line.empty()) last = line;
  }
  // Column 2 is the phase (report/run_files.hpp): a plain lower-case word.
  const auto a = last.find(',');
  if (a == std::string::npos) return "";
  const auto b = last.find(',', a + 1);
  return last.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
}

namespace {
// `cmd` with "MCQ_DOMAIN=<d>" and "--domain <d>" written as $DOMAIN.
std::string withSymbolicDomain(std::string cmd, int domain) {
  const std::string d = std::to_string(domain);
  for (const std::string& key : {std::string("MCQ_DOMAIN="), std::string("--domain "), std::string("netns exec mcq-g")}) {
    for (std::size_t at = cmd.find(key + d); at != std::string::npos; at = cmd.find(key + d, at + 1)) {
      const std::size_t end = at + key.size() + d.size();
      if (end < cmd.size() && cmd[end] != ' ') continue;  // 15 in "--domain 157"
      cmd.replace(at + key.size(), d.size(), "$DOMAIN");
    }
  }
  return cmd;
}
}  // namespace

std::optional<std::pair<std::string, double>> lastFlightStatus(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 8192);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  // The last line that is complete (ends with a newline) and is a row.
  const auto end = tail.rfind('\n');
  if (end == std::string::npos) return std::nullopt;
  const auto begin = tail.rfind('\n', end == 0 ? 0 : end - 1);
  const std::string line = tail.substr(begin == std::string::npos || begin >= end ? 0 : begin + 1,
                                       end - (begin == std::string::npos || begin >= end ? 0 : begin + 1));
  // seq,t_s,phase,mission_time_s,...
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string x; f.size() < 4 && std::getline(ss, x, ',');) f.push_back(x);
  if (f.size() < 4 || f[0] == "seq") return std::nullopt;
  char* e = nullptr;
  const double t = std::strtod(f[3].c_str(), &e);
  if (f[3].empty() || *e != '\0') return std::nullopt;
  return std::make_pair(f[2], t);
}

std::string formatSummary(const RunSummary& s) {
  std::ostringstream o;
  o << "scenario: " << s.scenario_name << "\n"
    << "command: " << (s.command_line.empty() ? "(not from a command line)" : s.command_line) << "\n"
    << "mcq_version: " << tool::version() << "\n"
    << "source_commit: " << tool::sourceCommit() << "\n"
    << "scenario_file: " << s.scenario_path << "\n"
    << "world: " << s.world << "\n"
    << "plan: " << s.plan << "\n"
    << "flight_config: " << (s.flight_config.empty() ? "(defaults)" : s.flight_config) << "\n"
    << "seed: " << s.seed << "\n"
    << "mode: " << (s.lockstep ? "lockstep" : "realtime") << "\n"
    << "dds_security: " << (s.security.empty() ? "off" : s.security) << "\n"
    << "outcome: " << s.outcome << "\n"
    << "clean_end: " << (s.clean ? "yes" : "no") << "\n"
    << "faults: " << s.faults << "\n"
    << "verdict: " << (s.verdict.empty() ? "(no expectations)" : s.verdict) << "\n"
    << "flight_restarts: " << s.flight_restarts.size() << "\n";
  for (std::size_t i = 0; i < s.flight_restarts.size(); ++i) {
    const auto& r = s.flight_restarts[i];
    o << "flight_restart_" << i + 1 << ": " << r.cause << ", exit " << r.exit_code << "; "
      << (r.restarted ? "restarted: " : "not restarted: ") << r.note << "\n";
  }
  for (const auto& step : s.steps) {
    o << "exit_" << step.name << ": ";
    if (step.exit_code)
      o << *step.exit_code;
    else
      o << "not run";
    o << "\n";
  }
  // The domain is the machine's (the first free one): shown as $DOMAIN here,
  // literally in machine.txt.
  for (const auto& step : s.steps) o << "command_" << step.name << ": " << withSymbolicDomain(step.command, s.domain) << "\n";
  const auto& l = s.layout;
  o << "run_dir: " << l.root << "\n"
    << "telemetry: " << l.telemetry_csv << "\n"
    << "events: " << l.events_csv << "\n"
    << "map_bt: " << l.map_bt << "\n"
    << "map_pcd: " << l.map_pcd << "\n"
    << "report: " << (s.report_path.empty() ? "(not built)" : s.report_path) << "\n"
    << "logs: " << l.logs_dir << "\n"
    << "machine: " << l.machine_txt << "\n";
  return o.str();
}

std::string formatMachine(const RunSummary& s) {
  std::ostringstream o;
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.1f", s.wall_time_s);
  char host[256] = "";
  if (::gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "unknown");
  o << "# of the machine, not of the mission (summary.txt is the same for a seed)\n"
    << "host: " << host << "\n"
    << "dds_domain: " << s.domain << "\n"
    << "dds_transports: "
    << dds::transportsText(dds::transportsFromEnv().profile)
    << (s.ground_link.empty() ? "" : "; the ground processes: " + dds::transportsText("mcq.participant.udp_only"))
    << "\n"
    << "wall_time_s: " << wall << "\n"
    << s.ground_link;
  for (const auto& step : s.steps) o << "command_" << step.name << ": " << step.command << "\n";
  for (std::size_t i = 0; i < s.flight_restarts.size(); ++i) {
    const auto& r = s.flight_restarts[i];
    char b[160];
    std::snprintf(b, sizeof b, "flight_restart_%zu: last status at mission time %.2f s, down %.1f s of wall time\n",
                  i + 1, r.mission_time_s, r.down_wall_s);
    o << b;
  }
  return o.str();
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// inputs/<role>-<file name>: the scenario and the plan are often both
// "default.yaml".
void copyInput(const std::string& from, const std::string& dir, const char* role, std::FILE* log) {
  std::error_code ec;
  fs::copy_file(from, fs::path(dir) / (std::string(role) + "-" + fs::path(from).filename().string()),
                fs::copy_options::overwrite_existing, ec);
  if (ec) std::fprintf(log, "[scenario] warning: cannot copy %s into %s: %s\n", from.c_str(), dir.c_str(),
                       ec.message().c_str());
}

SpawnSpec loggedTo(SpawnSpec spec, const std::string& log_path) {
  spec.log_path = log_path;
  return spec;
}

// True if the last line of the log that names a command's outcome says the
// command was never sent (mcq_ground found no flight to send it to).
bool neverSent(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("command '", 0) == 0) last = line;
  return last.find("(no flight stack discovered)") != std::string::npos;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// The flight's ground_link.lost_after_s as it would fly (mcq_flight
// --print-tuning, with the run's tuning file if any); throws if unreadable.
double flightLostAfter_s(const std::string& flight_exe, const std::string& config, const RunLayout& L) {
  const std::string out = (fs::path(L.logs_dir) / "flight-link-tuning.log").string();
  SpawnSpec print{flight_exe, {"--print-tuning"}, out, {}};
  if (!config.empty()) print.args.insert(print.args.begin(), {"--config", config});
  if (runToEnd(print, 30.0) != 0) throw ProcessError("mcq_flight --print-tuning failed: see " + out);
  std::ifstream in(out);
  bool section = false;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != ' ') section = line.rfind("ground_link:", 0) == 0;
    const auto at = line.find("lost_after_s:");
    if (section && at != std::string::npos) return std::stod(line.substr(at + 13));
  }
  throw ProcessError("no ground_link.lost_after_s in mcq_flight --print-tuning: see " + out);
}

}  // namespace

int runScenario(const ScenarioOptions& options, std::FILE* out, std::FILE* log,
                const std::atomic<bool>& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  Scenario sc = applyOverrides(loadScenarioYaml(options.scenario_path), options);
  const std::string bin = options.bin_dir.empty() ? selfBinDir() : options.bin_dir;
  // Link conditions: the ground in a network namespace of its own, made
  // below; what that needs is checked before anything is made.
  const LinkConditions& link_cond = sc.ground_link;
  LinkTools link_tools;
  if (link_cond.any()) {
    const char* path = std::getenv("PATH");
    link_tools = LinkTools::find(path ? path : "", bin);
    if (const std::string why = linkPrerequisiteProblem(static_cast<unsigned>(::geteuid()), link_tools); !why.empty())
      throw ProcessError("scenario " + options.scenario_path + " has ground_link delay_s " + fmt(link_cond.delay_s) +
                         " and loss " + fmt(link_cond.loss) + ", and cannot have them here: " + why);
  }
  // Absolute, so the command lines in summary.txt work from anywhere.
  sc.world = fs::absolute(sc.world).string();
  sc.plan = fs::absolute(sc.plan).string();

  const std::string out_dir =
      options.out_dir.empty()
          ? defaultRunDir(fs::current_path().string(), sc.name,
                          static_cast<std::int64_t>(std::time(nullptr)))
          : options.out_dir;
  const RunLayout L = RunLayout::at(fs::absolute(out_dir).string());
  L.create();
  copyInput(options.scenario_path, L.inputs_dir, "scenario", log);
  copyInput(sc.plan, L.inputs_dir, "plan", log);
  copyInput(sc.world, L.inputs_dir, "world", log);
  if (!options.strategy.empty() || options.time_budget_s) {
    // --strategy / --time-budget: the plan flown is the scenario's with
    // exploration.strategy or time_budget_s replaced, written beside the
    // inputs and uploaded instead.
    mission::MissionPlan p = loadPlanYaml(sc.plan);
    std::string what, name = "plan";
    if (!options.strategy.empty()) {
      p.exploration.strategy = options.strategy;
      what += " --strategy " + options.strategy;
      name += "-" + options.strategy;
    }
    if (options.time_budget_s) {
      // The scenario's allowance after the budget (return and landing) is kept.
      if (sc.sim_time_limit_s > 0)
        sc.sim_time_limit_s = std::max(sc.sim_time_limit_s, sc.sim_time_limit_s + *options.time_budget_s - p.time_budget_s);
      p.time_budget_s = *options.time_budget_s;
      char b[32];
      std::snprintf(b, sizeof b, "%g", *options.time_budget_s);
      what += std::string(" --time-budget ") + b;
      name += std::string("-") + b + "s";
    }
    const std::string path = (fs::path(L.inputs_dir) / (name + ".yaml")).string();
    std::ofstream(path) << "# " << sc.plan << " with" << what << "\n" << planToYaml(p);
    sc.plan = path;
  }
  // The plan as flown, self-contained: a trajectory's CSV pieces are files
  // beside the plan, so the copy alone would not reproduce the run; this one
  // has every point expanded (and the defaults filled in) and loads as is.
  double time_budget_s = 0.0;  // for the progress line
  try {
    const mission::MissionPlan flown = loadPlanYaml(sc.plan);
    time_budget_s = flown.time_budget_s;
    std::ofstream(fs::path(L.inputs_dir) / "plan-expanded.yaml")
        << "# " << sc.plan << " as uploaded (planToYaml: trajectory pieces expanded)\n"
        << planToYaml(flown);
  } catch (const std::exception& e) {
    std::fprintf(log, "[scenario] warning: plan-expanded.yaml not written: %s\n", e.what());
  }

  const std::string sim_exe = (fs::path(bin) / "mcq_sim").string();
  const std::string flight_exe = (fs::path(bin) / "mcq_flight").string();
  const std::string ground_exe = (fs::path(bin) / "mcq_ground").string();
  for (const auto& exe : {sim_exe, flight_exe, ground_exe})
    if (::access(exe.c_str(), X_OK) != 0)
      throw ProcessError("missing executable " + exe + " (build it first: ./mcq build)");

  // A domain of our own unless one was given: locked against every other
  // run and test on this machine (dds/domain_lock.hpp), held while we live.
  int domain = 0;
  std::optional<dds::DomainLock> domain_lock;
  if (options.domain) {
    domain = *options.domain;
  } else if ((domain_lock = dds::DomainLock::reserve(1, 232))) {
    domain = domain_lock->domain();
  } else {
    throw ProcessError("no free DDS domain in 1..232 (every one is locked by a run or a test): pass --domain");
  }
  std::vector<std::pair<std::string, std::string>> env{{"MCQ_DOMAIN", std::to_string(domain)}};

  // DDS-Security on unless switched off: the user's key folder, checked for
  // every process before anything starts, or a fresh one for this run (its
  // CA key deleted once signed: nothing else can join the run).
  namespace sec = dds::security;
  const sec::Settings security = sec::settingsFromOptions(options.keys_dir, options.no_security);
  std::string keys_dir;
  if (security.enabled) {
    if (security.keys_dir.empty()) {
      keys_dir = (fs::path(L.root) / "keys").string();
      fs::remove_all(keys_dir);
      sec::makeKeyFolder(keys_dir, {30, false, "openssl"});
    } else {
      keys_dir = fs::absolute(security.keys_dir).string();
      for (auto role : {dds::topology::Process::Sim, dds::topology::Process::Flight, dds::topology::Process::Ground})
        sec::checkRoleFiles(keys_dir, role);
    }
    env.emplace_back("MCQ_SECURITY", "on");
    env.emplace_back("MCQ_KEYS", keys_dir);
  } else {
    env.emplace_back("MCQ_SECURITY", "off");
  }

  RunSummary sum;
  sum.scenario_name = sc.name;
  sum.command_line = options.command_line;
  sum.scenario_path = fs::absolute(options.scenario_path).string();
  sum.world = sc.world;
  sum.plan = sc.plan;
  sum.seed = sc.seed;
  sum.lockstep = sc.lockstep;
  sum.domain = domain;
  sum.security = security.enabled ? "on (keys: " + keys_dir + ")" : "off";
  sum.layout = L;

  SpawnSpec sim{sim_exe,
                {"--world", sc.world, "--seed", std::to_string(sc.seed), "--domain", std::to_string(domain),
                 "--record", L.sim_dir, "--log-file", L.sim_log},
                L.sim_console_log, env};
  if (!sc.lockstep) sim.args.push_back("--realtime");
  if (sc.fault_count > 0) {
    // The simulator reads the `faults:` list from the scenario file itself.
    sim.args.push_back("--faults");
    sim.args.push_back(fs::absolute(sc.faults_file).string());
  }
  if (!sc.vehicle.empty()) {
    // The run's own copy of the vehicle file (inside the run folder, which a
    // container sees too); the scenario loader has checked it already.
    const std::string copy = (fs::path(L.inputs_dir) / ("vehicle-" + fs::path(sc.vehicle).filename().string())).string();
    std::error_code ec;
    fs::copy_file(sc.vehicle, copy, fs::copy_options::overwrite_existing, ec);
    if (ec) throw ProcessError("cannot copy vehicle " + sc.vehicle + " into " + L.inputs_dir + ": " + ec.message());
    sim.args.push_back("--vehicle");
    sim.args.push_back(copy);
  }
  sum.faults = sc.fault_count;
  if (sc.sim_time_limit_s > 0) {
    sim.args.push_back("--duration");
    sim.args.push_back(fmt(sc.sim_time_limit_s));
  }
  if (sc.flight_restart) {
    if (options.containers)
      throw tool::BadInputError("flight_restart: the test bench restarts host processes, not containers (no --containers)");
    // Lockstep: the simulator waits for the step's command while the flight
    // is down; its stall limit (60 s) must outlast the gap and the restart.
    sim.args.push_back("--stall-timeout");
    sim.args.push_back(fmt(60.0 + sc.flight_restart->down_s));
  }
  SpawnSpec flight{flight_exe, {"--log-dir", L.flight_dir, "--domain", std::to_string(domain)}, L.flight_log, env};
  if (!sc.flight_config.empty()) {
    // The run's own copy (inside the run folder, which a container sees too),
    // checked by the flight's own parser before anything starts: a bad file
    // is the scenario's error, not a flight that exits in mid-run.
    const std::string copy =
        (fs::path(L.inputs_dir) / ("flight-config-" + fs::path(sc.flight_config).filename().string())).string();
    std::error_code ec;
    fs::copy_file(sc.flight_config, copy, fs::copy_options::overwrite_existing, ec);
    if (ec) throw ProcessError("cannot copy flight_config " + sc.flight_config + " into " + L.inputs_dir + ": " + ec.message());
    const std::string check_log = (fs::path(L.logs_dir) / "flight-config-check.log").string();
    const std::string effective = (fs::path(L.inputs_dir) / "flight-tuning-effective.yaml").string();
    SpawnSpec check{flight_exe, {"--config", copy, "--print-tuning"}, check_log, {}};
    if (runToEnd(check, 30.0) != 0) {
      std::ifstream in(check_log);
      std::string line, last;
      while (std::getline(in, line))
        if (!line.empty()) last = line;
      throw tool::BadInputError("flight_config " + sc.flight_config + " rejected: " + last);
    }
    {
      // The printed tuning without the log's command line ("==> ...").
      std::ifstream in(check_log);
      std::ofstream eff(effective);
      eff << "# the tuning mcq_flight read from " << sc.flight_config << " (mcq_flight --print-tuning)\n";
      std::string line;
      while (std::getline(in, line))
        if (line.rfind("==> ", 0) != 0) eff << line << "\n";
    }
    flight.args.push_back("--config");
    flight.args.push_back(copy);
    sum.flight_config = copy;
  }
  // Test bench: cuts of the ground link, made by the flight on simulated time.
  for (const auto& o : sc.ground_link_outages) {
    flight.args.push_back("--ground-link-outage");
    flight.args.push_back(fmt(o.at_s) + ":" + fmt(o.for_s));
  }
  // Link conditions (docs/ground-link.md). The delay is wall-clock network
  // delay, each way; every wait of the run that needs answers from across
  // the link allows for it: discovery (with its secure handshake) and the
  // answer are some twelve one-way trips, a sample lost on the way is
  // repaired a heartbeat period and a round trip later.
  const double link_delay_s = link_cond.delay_s;
  const double link_allowance_s = link_cond.any() ? 3.0 + 12.0 * link_delay_s : 0.0;
  const double upload_timeout_s = options.upload_timeout_s + link_allowance_s;
  const double command_timeout_s = options.command_timeout_s + link_allowance_s;
  const double map_timeout_s = options.map_timeout_s + link_allowance_s;
  const double start_retry_s = options.start_retry_s + link_allowance_s;
  if (link_cond.any()) {
    // Lockstep: a step where the flight would call the link lost waits for
    // the ground's heartbeat for a round trip and two repairs, so a delayed
    // link that still answers is never called lost (it paces the mission).
    flight.args.push_back("--ground-link-wait-s");
    flight.args.push_back(fmt(8.0 + 6.0 * link_delay_s));
    if (!sc.lockstep && link_delay_s > 0.0) {
      // Real time: mission time is wall time, and the proof of the link is a
      // round trip old at best (a status every 0.5 s, a heartbeat on each).
      const double lost_after_s = flightLostAfter_s(flight_exe, sum.flight_config, L);
      const double need_s = 2.0 * link_delay_s + 1.5;
      if (lost_after_s <= need_s)
        throw tool::BadInputError("ground_link.delay_s " + fmt(link_delay_s) + " in real time needs the flight's tuning " +
                                  "ground_link.lost_after_s above " + fmt(need_s) + " s (a round trip, a status period "
                                  "and a heartbeat period), and it is " + fmt(lost_after_s) +
                                  " s: set it in the scenario's flight_config (docs/ground-link.md)");
    }
  }
  if (sc.map_snapshot_every_s > 0.0) {
    // Map snapshots for coverage over time, if this flight build has them;
    // without, the run goes on with the final map only (and says so).
    const std::string help_log = (fs::path(L.logs_dir) / "flight-help.log").string();
    runToEnd(SpawnSpec{flight_exe, {"--help"}, help_log, {}}, 30.0);
    std::ifstream in(help_log);
    const std::string help((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (help.find("--map-snapshot-every-s") != std::string::npos) {
      flight.args.push_back("--map-snapshot-every-s");
      flight.args.push_back(fmt(sc.map_snapshot_every_s));
    } else {
      std::fprintf(log, "[scenario] warning: map_snapshot_every_s %s: this mcq_flight has no --map-snapshot-every-s; "
                   "only the final map is saved\n", fmt(sc.map_snapshot_every_s).c_str());
    }
  }
  std::string podman;
  std::vector<std::string> containers;  // names, removed at the end
  if (options.containers) {
    const char* path = std::getenv("PATH");
    podman = findPodman(path ? path : "");
    for (const auto& image : {options.sim_image, options.flight_image})
      if (runToEnd(loggedTo(imageCheck(podman, image), L.ground_log), 60.0) != 0)
        throw ProcessError("--containers: no image " + image + " (build the images: ./mcq container build)");
    // An image left from another build flies other code than the one the
    // run claims: compare its binary's digest with the build tree's.
    if (!options.allow_stale_images) {
      const std::string tmp = (fs::path(L.root) / "logs" / "image-digest.txt").string();
      auto output = [&](const SpawnSpec& s) {
        fs::remove(tmp);
        runToEnd(s, 60.0);
        std::ifstream in(tmp);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      };
      for (const auto& [image, exe] : {std::pair{options.sim_image, sim_exe}, std::pair{options.flight_image, flight_exe}}) {
        const std::string why = staleImageReason(image, digestIn(output(imageDigestQuery(podman, image, tmp))), exe,
                                                 digestIn(output(fileDigest(exe, tmp))));
        if (!why.empty()) throw ProcessError("--containers: " + why);
      }
      fs::remove(tmp);
    }
    // Same paths inside as outside: the arguments stay those of the host run.
    const std::string world_dir = fs::path(sc.world).parent_path().string();
    const std::string tag = std::to_string(domain) + "-" + std::to_string(::getpid());
    containers = {"mcq-sim-" + tag, "mcq-flight-" + tag};
    // The key folder, read-only, when it is not the run's own (inside L.root).
    std::vector<std::string> ro_keys;
    if (!keys_dir.empty() && fs::path(keys_dir).string().rfind(L.root + "/", 0) != 0) ro_keys.push_back(keys_dir);
    std::vector<std::string> sim_ro = ro_keys;
    sim_ro.push_back(world_dir);
    sim = containerized(sim, {podman, options.sim_image, containers[0], {L.root}, sim_ro});
    flight = containerized(flight, {podman, options.flight_image, containers[1], {L.root}, ro_keys});
  }
  // The ground's DDS processes: with link conditions inside the ground's
  // namespace, UDP only, told the link's delay.
  const LinkNames link_names = LinkNames::forDomain(domain);
  auto env_ground = env;
  std::vector<std::string> link_args;
  if (link_cond.any()) {
    env_ground.emplace_back("MCQ_DDS_UDP_ONLY", "1");
    if (link_delay_s > 0.0) link_args = {"--link-delay", fmt(link_delay_s)};
  }
  auto acrossLink = [&](SpawnSpec spec) {
    return link_cond.any() ? insideNamespace(spec, link_names, link_tools.ip) : spec;
  };
  std::vector<std::string> record_args = link_args;
  record_args.insert(record_args.end(), {"record", "--out", L.root, "--until-end"});
  if (!sc.lockstep) record_args.push_back("--realtime");  // best-effort scans, as the simulator writes them
  if (!options.mcap) record_args.push_back("--no-mcap");
  const SpawnSpec record = acrossLink({ground_exe, record_args, L.ground_log, env_ground});
  // One issuer for every ground command of the run: the flight's events name it,
  // and a run's records must not depend on process ids.
  auto ground = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {"--issuer", "ground"});
    args.insert(args.begin(), link_args.begin(), link_args.end());
    return acrossLink(SpawnSpec{ground_exe, std::move(args), L.ground_log, env_ground});
  };
  // Over a delayed link a new ground process takes tens of seconds to find
  // the flight (discovery and the secure handshake take several round
  // trips): the start's and the map's processes are started ahead of time
  // (the start's beside the upload, the map's once the mission flies) and
  // send when their file appears (mcq_ground --send-after); once it exists, a
  // process started again sends at once.
  const bool ahead = link_delay_s > 0.0;
  const std::string start_go = (fs::path(L.logs_dir) / "start.go").string();
  const std::string map_go = (fs::path(L.logs_dir) / "map.go").string();
  auto sendAfter = [&](const std::string& file, std::vector<std::string> args) {
    if (ahead) args.insert(args.begin(), {"--send-after", file});
    return args;
  };
  auto go = [&](const std::string& file) {
    if (ahead) std::ofstream(file) << "go\n";
  };
  SpawnSpec upload = ground({"upload", sc.plan, "--timeout", fmt(upload_timeout_s)});
  SpawnSpec start = ground(sendAfter(start_go, {"start", "--plan", sc.plan, "--timeout", fmt(command_timeout_s)}));
  SpawnSpec map = ground(sendAfter(map_go, {"map", "get", L.map_bt, "--pcd", L.map_pcd, "--xyz", L.map_xyz,
                                            "--timeout", fmt(map_timeout_s)}));
  // The report reads the run folder only: no DDS, no link.
  SpawnSpec report{ground_exe, {"--issuer", "ground", "report", L.root}, L.ground_log, env};

  enum { kSim, kFlight, kRecord, kUpload, kStart, kMap, kReport };
  sum.steps = {{"sim", commandLine(sim), {}},       {"flight", commandLine(flight), {}},
               {"record", commandLine(record), {}}, {"upload", commandLine(upload), {}},
               {"start", commandLine(start), {}},   {"map", commandLine(map), {}},
               {"report", commandLine(report), {}}};

  std::fprintf(log, "[scenario] %s: run dir %s, DDS domain %d, seed %llu, %s\n", sc.name.c_str(),
               L.root.c_str(), domain, static_cast<unsigned long long>(sc.seed),
               sc.lockstep ? "lockstep" : "real time");
  if (options.containers)
    std::fprintf(log, "[scenario] sim and flight in containers %s, %s (podman, host network and IPC)\n",
                 options.sim_image.c_str(), options.flight_image.c_str());
  // The ground's namespace, before any participant starts (each one finds
  // its interfaces when it starts), and gone after every child (declared
  // first, destroyed last), on every way out of this function.
  std::optional<GroundLinkNamespace> link;
  if (link_cond.any()) {
    GroundLinkNamespace::Options lo;
    lo.domain = domain;
    lo.conditions = link_cond;
    lo.tools = link_tools;
    lo.seed = sc.seed;
    lo.log_path = (fs::path(L.logs_dir) / "link.log").string();
    lo.delay_line_log = (fs::path(L.logs_dir) / "link-delay.log").string();
    if (const char* e = std::getenv("MCQ_LINK_EMULATOR")) lo.emulator = e;
    link.emplace(lo);
    std::fprintf(log, "[scenario] ground link: delay %s s, loss %s each way; ground processes in network namespace %s "
                      "(%s, UDP only), vehicle side %s; %s\n",
                 fmt(link_delay_s).c_str(), fmt(link_cond.loss).c_str(), link_names.netns.c_str(),
                 link_names.ground_ip.c_str(), link_names.vehicle_ip.c_str(),
                 link->emulator() == LinkEmulator::Netem ? "tc netem on both ends of the veth pair"
                                                         : "no netem in this kernel: the delay line (NFQUEUE)");
  }
  std::optional<Child> viewer;
  // The recorder first, so it sees every event from the start.
  Child rec = Child::spawn(record);
  Child simc = Child::spawn(sim);
  Child flc = Child::spawn(flight);

  std::string outcome;
  std::optional<Child> start_ahead, map_ahead;
  if (ahead) start_ahead.emplace(Child::spawn(start));
  const int up_rc = runToEnd(upload, upload_timeout_s + 10.0);
  sum.steps[kUpload].exit_code = up_rc;
  if (up_rc != 0) {
    if (start_ahead) start_ahead->stop(5.0);
    outcome = up_rc == tool::kExitCheckFailed ? "plan rejected"
              : up_rc == tool::kExitBadInput  ? "plan invalid"
                                              : "plan upload unanswered";
  } else {
    // The flight may still be coming up (e.g. no vehicle state yet while the
    // simulator loads a large world) and say so by rejecting the start: ask
    // again for a while. Only on a rejection (exit 1), or when the start was
    // never sent (no flight discovered by that ground process: on a loaded
    // machine the secure handshake of a new participant has taken longer than
    // the timeout): after an unanswered start it may have been executed, so it
    // is never repeated.
    const auto start_t0 = std::chrono::steady_clock::now();
    int st_rc = 0;
    if (start_ahead) {
      go(start_go);
      const auto rc = start_ahead->waitFor(command_timeout_s + 10.0);
      st_rc = rc ? *rc : start_ahead->stop(2.0);
    } else {
      st_rc = runToEnd(start, command_timeout_s + 10.0);
    }
    while ((st_rc == tool::kExitCheckFailed || (st_rc == tool::kExitRuntimeFailure && neverSent(L.ground_log))) && secondsSince(start_t0) < start_retry_s &&
           !stop.load()) {
      std::this_thread::sleep_for(std::chrono::seconds(2));
      st_rc = runToEnd(start, command_timeout_s + 10.0);
    }
    sum.steps[kStart].exit_code = st_rc;
    if (st_rc != 0) outcome = st_rc == tool::kExitCheckFailed ? "start rejected" : "start unanswered";
  }
  std::fprintf(log, "[scenario] upload exit %d%s\n", up_rc, outcome.empty() ? ", mission started" : "");
  if (outcome.empty() && ahead) map_ahead.emplace(Child::spawn(map));
  if (outcome.empty()) {
    // The live view (mcq_ground view) for Foxglove, when asked for: a reader of
    // the mission like the recorder, which changes nothing the mission computes.
    // Started once the mission has started, so that its participant's secure
    // handshakes do not compete with the mission's own on a busy machine (the
    // flight's view topics and the status are latched; the trajectory begins
    // a moment into the take-off).
    if (options.view_port >= 0) {
      // Across the link it listens on the ground's address of the pair (the
      // namespace's 127.0.0.1 is not this machine's).
      const std::string host = link_cond.any() ? link_names.ground_ip : "127.0.0.1";
      std::vector<std::string> view_args = link_args;
      view_args.insert(view_args.end(), {"view", "--port", std::to_string(options.view_port), "--host", host});
      const SpawnSpec view = acrossLink({ground_exe, view_args, (fs::path(L.logs_dir) / "view.log").string(), env_ground});
      viewer.emplace(Child::spawn(view));
      const std::string url = options.view_port > 0 ? "ws://" + host + ":" + std::to_string(options.view_port)
                                                    : "ws://" + host + " (a free port: its log names it)";
      std::fprintf(log, "[scenario] live view for Foxglove: %s (Open connection -> Foxglove WebSocket; "
                        "layout docs/foxglove-layout.json; log %s)\n",
                   url.c_str(), view.log_path.c_str());
    }
  }

  if (outcome.empty()) {
    const ProgressMode mode = progressModeFor(log, options.quiet);
    ProgressReporter progress(log, mode, L.telemetry_csv, time_budget_s,
                              options.progress_every_s > 0        ? options.progress_every_s
                              : mode == ProgressMode::kInPlace ? 0.5
                                                                 : 10.0);
    // Wait for the recorder (mission end), a dead process, or the wall limit.
    // The flight is watched (docs/restart.md): the scenario's flight_restart
    // kills it (SIGKILL) at its mission time and starts it again with
    // --recover after down_s; a flight that dies by itself is started again
    // at once, at most max_flight_restarts times.
    SpawnSpec recover = flight;
    recover.args.push_back("--recover");
    recover.args.push_back(L.flight_dir);
    bool fault_done = !sc.flight_restart;
    bool restart_pending = false;  // killed by the fault, restarted at restart_at
    std::chrono::steady_clock::time_point restart_at, down_since;
    int unexpected = 0;
    double last_mission_s = -1.0;
    const std::string status_log = (fs::path(L.flight_dir) / "status_log.csv").string();
    const std::string checkpoint = (fs::path(L.flight_dir) / "checkpoint" / "checkpoint.txt").string();
    auto restartFlight = [&](RunSummary::FlightRestart& r) {
      r.down_wall_s = secondsSince(down_since);
      // A participant id of its own (so ports of its own): with shared memory
      // a new flight on the dead one's port went unheard by the simulator
      // (dds/transport_env.hpp); kept so that the peers' discovery data of
      // the dead flight never meets the new one. 100, 101, ... for the restarts.
      SpawnSpec again = recover;
      again.env.emplace_back("MCQ_DDS_PARTICIPANT_ID", std::to_string(100 + sum.flight_restarts.size() - 1));
      flc = Child::spawn(again);
      r.restarted = true;
      r.note = "mcq_flight --recover " + L.flight_dir;
      std::fprintf(log, "[scenario] flight restarted with --recover after %.1f s down\n", r.down_wall_s);
    };
    for (;;) {
      progress.poll(secondsSince(t0));
      if (!rec.running()) break;
      if (!fault_done && flc.running()) {
        if (const auto st = lastFlightStatus(status_log); st && st->first != "idle" && st->second >= sc.flight_restart->at_s) {
          RunSummary::FlightRestart r;
          r.cause = "flight_restart fault at mission time " + fmt(sc.flight_restart->at_s) + " s (SIGKILL)";
          r.mission_time_s = st->second;
          r.exit_code = flc.kill();
          down_since = std::chrono::steady_clock::now();
          std::fprintf(log, "[scenario] flight_restart: mcq_flight killed at mission time %.2f s (exit %d); down for %s s\n",
                       st->second, r.exit_code, fmt(sc.flight_restart->down_s).c_str());
          sum.flight_restarts.push_back(r);
          restart_at = down_since + std::chrono::microseconds(static_cast<long long>(sc.flight_restart->down_s * 1e6));
          restart_pending = true;
          fault_done = true;
        }
      }
      if (restart_pending && std::chrono::steady_clock::now() >= restart_at) {
        restart_pending = false;
        restartFlight(sum.flight_restarts.back());
      }
      if (!restart_pending && flc.running())
        if (const auto st = lastFlightStatus(status_log)) last_mission_s = st->second;
      if (!simc.running()) {
        rec.waitFor(5.0);
        if (rec.running()) outcome = "simulator stopped";
        break;
      }
      if (!restart_pending && !flc.running()) {
        // Died by itself: the watchdog's part.
        RunSummary::FlightRestart r;
        r.cause = "died unexpectedly";
        r.exit_code = flc.exitCode().value_or(-1);
        r.mission_time_s = last_mission_s;
        down_since = std::chrono::steady_clock::now();
        std::fprintf(log, "[scenario] mcq_flight exited with code %d while the mission ran\n", r.exit_code);
        if (options.containers) r.note = "not with --containers";
        else if (unexpected >= options.max_flight_restarts)
          r.note = "at most " + std::to_string(options.max_flight_restarts) + " restarts (--max-flight-restarts)";
        else if (!fs::exists(checkpoint)) r.note = "no checkpoint yet (" + checkpoint + ")";
        if (r.note.empty()) {
          ++unexpected;
          sum.flight_restarts.push_back(r);
          restartFlight(sum.flight_restarts.back());
        } else {
          sum.flight_restarts.push_back(r);
          // Give the recorder a moment to see the last status, then stop.
          rec.waitFor(5.0);
          if (rec.running()) outcome = "flight stack exited";
          break;
        }
      }
      if (stop.load()) {
        outcome = "interrupted";
        break;
      }
      if (secondsSince(t0) > sc.wall_time_limit_s) {
        outcome = "wall time limit";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    progress.finish();
    if (outcome.empty()) {
      const std::string phase = lastPhase(L.telemetry_csv);
      if (rec.exitCode() == 0)
        outcome = phase.empty() ? "ended" : phase;
      else
        outcome = "recorder exited with code " + std::to_string(rec.exitCode().value_or(-1));
    }
  }
  std::fprintf(log, "[scenario] outcome: %s after %.1f s\n", outcome.c_str(), secondsSince(t0));

  if (flc.running()) {
    go(map_go);
    if (map_ahead && map_ahead->running()) {
      const auto rc = map_ahead->waitFor(map_timeout_s + 10.0);
      sum.steps[kMap].exit_code = rc ? *rc : map_ahead->stop(2.0);
    } else {
      sum.steps[kMap].exit_code = runToEnd(map, map_timeout_s + 10.0);
    }
  }
  if (map_ahead) map_ahead->stop(2.0);
  sum.steps[kFlight].exit_code = flc.stop(options.stop_grace_s);
  sum.steps[kSim].exit_code = simc.stop(options.stop_grace_s);
  sum.steps[kRecord].exit_code = rec.stop(5.0);
  if (viewer) viewer->stop(5.0);
  if (link) {
    if (!link->emulatorRunning())
      std::fprintf(log, "[scenario] warning: the delay line stopped during the run (logs/link-delay.log): the link was "
                        "cut from then on\n");
    link->remove();
    sum.ground_link = link->machineText();
    std::fprintf(log, "[scenario] ground link removed; what crossed it:\n%s", sum.ground_link.c_str());
  }
  // A podman run killed after its grace period leaves its container behind.
  for (const auto& name : containers) runToEnd(loggedTo(containerRemoval(podman, name), L.ground_log), 60.0);

  const int rep_rc = runToEnd(report, 120.0);
  sum.steps[kReport].exit_code = rep_rc;
  if (rep_rc == 0) sum.report_path = L.report_html;

  sum.outcome = outcome;
  sum.clean = outcome == "landed" && sum.steps[kRecord].exit_code == 0;
  // A scenario with expectations is a test case: its verdict decides.
  std::vector<ExpectationCheck> checks;
  if (sc.expect.any()) {
    checks = checkExpectations(sc.expect, L.root);
    std::size_t failed = 0;
    for (const auto& c : checks) failed += c.pass ? 0 : 1;
    sum.verdict = failed == 0 ? "PASS" : "FAIL (" + std::to_string(failed) + " of " + std::to_string(checks.size()) + " checks)";
    std::ofstream v(L.verdict_txt);
    v << verdictText(checks);
    for (const auto& c : checks)
      std::fprintf(log, "[scenario] %s %s: %s\n", c.pass ? "PASS" : "FAIL", c.name.c_str(), c.detail.c_str());
  }
  sum.wall_time_s = secondsSince(t0);
  {
    std::ofstream s(L.summary_txt);
    s << formatSummary(sum);
    std::ofstream m(L.machine_txt);
    m << formatMachine(sum);
  }
  std::fprintf(log, "[scenario] summary: %s\n", L.summary_txt.c_str());
  if (!sum.verdict.empty()) std::fprintf(out, "verdict: %s (%s)\n", sum.verdict.c_str(), L.verdict_txt.c_str());
  if (rep_rc == 0)
    std::fprintf(out, "%s\n", L.report_html.c_str());
  else
    std::fprintf(out, "report not built (see %s); run dir %s\n", L.ground_log.c_str(), L.root.c_str());
  std::fflush(out);
  if (sc.expect.any() ? !allPass(checks) : !sum.clean) return tool::kExitCheckFailed;
  return rep_rc == 0 ? tool::kExitOk : tool::kExitRuntimeFailure;
}

}  // namespace mcq::ground::app
