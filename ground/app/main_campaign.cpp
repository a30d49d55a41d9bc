// mcq_campaign: fly a campaign (several scenario runs) and compare them.
//   mcq_campaign CAMPAIGN.yaml [--out DIR] [--only LABEL]... [--containers] [--wall-limit S]
// Every run goes into DIR/<label>/ (a full mcq_scenario run directory); the
// comparison of all runs and baselines into DIR/comparison/; a summary into
// DIR/campaign.txt. See docs/comparison.md.
#include <atomic>
#include <csignal>
#include <cstdio>


#include "app/campaign_runner.hpp"
#include "plan/plan_error.hpp"
#include "tool/cli.hpp"
#include "tool/exit_codes.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }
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
  int domain = -1;
  auto* domain_opt = app.add_option("--domain", domain, "DDS domain of every run (default: a free one of 1..232, locked for the run)")
                         ->check(CLI::Range(0, 232));
  mcq::tool::addVersionFlag(app, "mcq_campaign");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;
  o.scenario.command_line = mcq::tool::commandLineOf(argc, argv);
  if (*domain_opt) o.scenario.domain = domain;
  if (*wall_opt) o.scenario.wall_limit_s = wall;

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    return app::runCampaign(o, stdout, stderr, g_stop);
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
