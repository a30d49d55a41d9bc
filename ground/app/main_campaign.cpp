// mcq_campaign: fly a campaign (several scenario runs) and compare them.
//   mcq_campaign CAMPAIGN.yaml [--out DIR] [--only LABEL]... [--jobs N] [--resume] [--containers] [--wall-limit S]
//   mcq_campaign CAMPAIGN.yaml --slurm [--slurm-option OPT]... [--slurm-wait] [--slurm-dry-run]
//   mcq_campaign CAMPAIGN.yaml --out DIR --task I | --compare-only   (what the Slurm jobs run)
//   mcq_campaign CAMPAIGN.yaml --out DIR --soak   (then every run checked: docs/campaigns.md "Soak")
// Every run goes into DIR/<label>/ (a full mcq_scenario run directory); the
// comparison of all runs and baselines into DIR/comparison/; a summary into
// DIR/campaign.txt. See docs/comparison.md.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/campaign_runner.hpp"
#include "app/scenario_runner.hpp"
#include "app/slurm_submit.hpp"
#include "plan/campaign_yaml.hpp"
#include "plan/plan_error.hpp"
#include "report/soak_check.hpp"
#include "tool/cli.hpp"
#include "tool/exit_codes.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

// --soak: every run folder of the campaign checked (report/soak_check.hpp),
// a line each on `out` and in <dir>/soak.txt. 0 when every run is clean.
int soakCheck(const std::string& dir, std::FILE* out) {
  namespace fs = std::filesystem;
  std::vector<fs::path> runs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory() && fs::exists(e.path() / "inputs")) runs.push_back(e.path());
  std::sort(runs.begin(), runs.end());
  std::string text;
  std::size_t bad = 0;
  for (const auto& r : runs) {
    const auto problems = mcq::ground::soakProblems(r.string());
    if (!problems.empty()) ++bad;
    text += "soak: " + r.filename().string() + ": " + (problems.empty() ? "clean" : std::to_string(problems.size()) + " problem(s)") + "\n";
    for (const auto& p : problems) text += "  " + p + "\n";
  }
  text += "soak: " + std::to_string(runs.size() - bad) + " of " + std::to_string(runs.size()) + " runs clean\n";
  if (runs.empty()) text += "soak: no run folder in " + dir + "\n";
  std::fputs(text.c_str(), out);
  std::ofstream(fs::path(dir) / "soak.txt") << text;
  return bad == 0 && !runs.empty() ? mcq::tool::kExitOk : mcq::tool::kExitCheckFailed;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace mcq::ground;
  CLI::App app{"mcq_campaign: fly every run of a campaign file, then compare them (and any baselines)"};
  app::CampaignOptions o;
  double wall = 0.0;
  app.add_option("campaign", o.campaign_path, "campaign YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--out", o.out_dir, "campaign directory (default runs/<campaign>-<UTC time>)");
  app.add_option("--only", o.only, "fly only these labels (others' runs already in --out are compared)");
  auto* wall_opt = app.add_option("--wall-limit", wall, "wall-time limit of each run, s")->check(CLI::PositiveNumber);
  app.add_option("--bin-dir", o.scenario.bin_dir, "folder of mcq_sim, mcq_flight, mcq_ground (default: this one's)");
  app.add_flag("--containers", o.scenario.containers, "run mcq_sim and mcq_flight as podman containers");
  app.add_flag("--allow-stale-images", o.scenario.allow_stale_images,
               "with --containers: fly images even if their binaries are not this build's");
  app.add_flag("--quiet", o.scenario.quiet, "no progress line during each run");
  app.add_option("--jobs", o.jobs, "runs flown at once, each on a DDS domain of its own (default 1)")
      ->check(CLI::Range(1, 64));
  app.add_flag("--resume", o.resume, "keep the runs whose folder in --out already has a summary.txt with an outcome");
  std::size_t task = 0;
  auto* task_opt = app.add_option("--task", task, "fly only run I (0-based, matrix expanded) into --out; compare nothing");
  app.add_flag("--compare-only", o.compare_only, "fly nothing: compare the runs already in --out");
  app::SlurmOptions slurm;
  bool use_slurm = false;
  app.add_flag("--slurm", use_slurm, "submit the campaign to Slurm: a job array of its runs and a compare job after it");
  app.add_option("--slurm-option", slurm.sbatch_options, "an sbatch option for both jobs, e.g. --slurm-option=--partition=P")
      ->allow_extra_args(false);
  app.add_option("--slurm-cpus", slurm.cpus_per_task, "CPUs of each run's task (default 2)")->check(CLI::Range(1, 256));
  app.add_flag("--slurm-wait", slurm.wait, "with --slurm: return when the compare job ended, with its exit code");
  app.add_flag("--slurm-dry-run", slurm.dry_run, "with --slurm: write the job scripts into --out/slurm, submit nothing");
  bool soak = false;
  app.add_flag("--soak", soak,
               "after the runs, check each one: it passed, no process failed or crashed, no telemetry row was lost "
               "(<out>/soak.txt; needs --out)");
  int domain = -1;
  auto* domain_opt = app.add_option("--domain", domain, "DDS domain of every run (default: a free one of 1..232, locked for the run)")
                         ->check(CLI::Range(0, 232));
  mcq::tool::addVersionFlag(app, "mcq_campaign");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;
  o.scenario.command_line = mcq::tool::commandLineOf(argc, argv);
  if (*domain_opt) o.scenario.domain = domain;
  if (*wall_opt) o.scenario.wall_limit_s = wall;
  if (*task_opt) o.task = task;
  if ((slurm.wait || slurm.dry_run || !slurm.sbatch_options.empty()) && !use_slurm) {
    std::fprintf(stderr, "mcq_campaign: --slurm-wait, --slurm-dry-run and --slurm-option go with --slurm\n");
    return mcq::tool::kExitBadInput;
  }
  if (use_slurm && (o.task || o.compare_only || o.jobs > 1 || *domain_opt || o.resume || !o.only.empty())) {
    std::fprintf(stderr, "mcq_campaign: --slurm submits every run as its own task: leave out --task, --compare-only, "
                         "--jobs, --domain, --resume and --only\n");
    return mcq::tool::kExitBadInput;
  }

  if (soak && (o.out_dir.empty() || use_slurm || o.task)) {
    std::fprintf(stderr, "mcq_campaign: --soak needs --out DIR and goes without --slurm and --task\n");
    return mcq::tool::kExitBadInput;
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    if (use_slurm) {
      namespace fs = std::filesystem;
      const Campaign c = loadCampaignYaml(o.campaign_path);
      app::SlurmCampaign sc;
      sc.name = c.name;
      sc.campaign_path = fs::absolute(o.campaign_path).string();
      sc.out_dir = fs::absolute(o.out_dir.empty() ? app::defaultRunDir(".", c.name, static_cast<std::int64_t>(std::time(nullptr)))
                                                  : o.out_dir).string();
      sc.campaign_exe = (fs::path(app::selfBinDir()) / "mcq_campaign").string();
      sc.runs = c.runs.size();
      if (!o.scenario.bin_dir.empty()) sc.run_args.insert(sc.run_args.end(), {"--bin-dir", fs::absolute(o.scenario.bin_dir).string()});
      if (o.scenario.wall_limit_s) sc.run_args.insert(sc.run_args.end(), {"--wall-limit", std::to_string(*o.scenario.wall_limit_s)});
      if (o.scenario.containers) sc.run_args.push_back("--containers");
      if (o.scenario.allow_stale_images) sc.run_args.push_back("--allow-stale-images");
      const auto jobs = app::submitToSlurm(sc, slurm, stderr);
      std::printf("campaign: %s\nruns: %zu\nout: %s\nrun_script: %s\ncompare_script: %s\n", c.name.c_str(), sc.runs,
                  sc.out_dir.c_str(), jobs.run_script.c_str(), jobs.compare_script.c_str());
      if (!slurm.dry_run)
        std::printf("array_job: %s\ncompare_job: %s\n", jobs.array_job_id.c_str(), jobs.compare_job_id.c_str());
      if (slurm.wait) return jobs.compare_exit;
      return mcq::tool::kExitOk;
    }
    const int rc = app::runCampaign(o, stdout, stderr, g_stop);
    if (!soak) return rc;
    const int soak_rc = soakCheck(o.out_dir, stdout);
    return rc != 0 ? rc : soak_rc;
  } catch (const PlanError& e) {
    std::fprintf(stderr, "mcq_campaign: %s is invalid:\n%s", e.source().c_str(), issueLines(e).c_str());
    return mcq::tool::kExitBadInput;
  } catch (const mcq::tool::BadInputError& e) {
    std::fprintf(stderr, "mcq_campaign: %s\n", e.what());
    return mcq::tool::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcq_campaign: error: %s\n", e.what());
    return mcq::tool::kExitRuntimeFailure;
  }
}
