#include "app/campaign_runner.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "plan/campaign_yaml.hpp"
#include "report/comparison.hpp"
#include "report/run_metrics.hpp"
#include "tool/exit_codes.hpp"

namespace mcq::ground::app {

namespace fs = std::filesystem;

std::string summaryValue(const std::string& path, const std::string& key) {
  std::ifstream f(path);
  std::string line;
  const std::string prefix = key + ": ";
  while (std::getline(f, line))
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  return "";
}

namespace {

bool hasRecord(const fs::path& run_dir) { return !runRecordFile(run_dir.string()).empty(); }

}  // namespace

int runCampaign(const CampaignOptions& o, std::FILE* out, std::FILE* log, const std::atomic<bool>& stop) {
  const Campaign c = loadCampaignYaml(o.campaign_path);  // throws ScenarioError
  for (const auto& l : o.only) {
    bool found = false;
    for (const auto& r : c.runs) found = found || r.label == l;
    if (!found) throw std::runtime_error("--only " + l + ": the campaign has no run of that label");
  }
  if (o.jobs < 1) throw tool::BadInputError("--jobs must be at least 1");
  if (o.jobs > 1 && o.scenario.domain)
    throw tool::BadInputError("--jobs " + std::to_string(o.jobs) +
                              " flies runs at once, each on a DDS domain of its own: leave --domain out");
  const std::string out_dir =
      o.out_dir.empty() ? defaultRunDir(".", c.name, static_cast<std::int64_t>(std::time(nullptr))) : o.out_dir;
  fs::create_directories(out_dir);

  std::vector<CampaignRunResult> results(c.runs.size());
  std::mutex log_mutex;
  // One run, into results[i]; with several jobs its runner writes to its own log.
  auto fly = [&](std::size_t i) {
    const auto& run = c.runs[i];
    CampaignRunResult& res = results[i];
    res.label = run.label;
    res.run_dir = (fs::path(out_dir) / run.label).string();
    const bool selected = o.only.empty() || std::find(o.only.begin(), o.only.end(), run.label) != o.only.end();
    const std::string earlier = (fs::path(res.run_dir) / "summary.txt").string();
    if (selected && o.resume && !summaryValue(earlier, "outcome").empty()) {
      res.kept = true;
      const bool passed = summaryValue(earlier, "clean_end") == "yes" ||
                          summaryValue(earlier, "verdict").rfind("PASS", 0) == 0;
      res.exit_code = passed ? tool::kExitOk : tool::kExitCheckFailed;
      std::lock_guard<std::mutex> lock(log_mutex);
      std::fprintf(log, "mcq_campaign: run '%s' kept (--resume): %s\n", run.label.c_str(), earlier.c_str());
      std::fflush(log);
    } else if (selected && !stop.load()) {
      ScenarioOptions so = o.scenario;
      so.scenario_path = run.scenario;
      so.out_dir = res.run_dir;
      if (run.seed) so.seed = *run.seed;
      if (!run.world.empty()) so.world_override = run.world;
      if (!run.flight_config.empty()) so.flight_config_override = run.flight_config;
      if (!run.strategy.empty()) so.strategy = run.strategy;
      std::FILE* run_log = log;
      const std::string run_log_path = (fs::path(out_dir) / (run.label + ".log")).string();
      if (o.jobs > 1) {
        so.quiet = true;
        run_log = std::fopen(run_log_path.c_str(), "w");
        if (!run_log) run_log = log;
      }
      {
        std::lock_guard<std::mutex> lock(log_mutex);
        std::fprintf(log, "mcq_campaign: run '%s' (%s) into %s%s\n", run.label.c_str(), run.scenario.c_str(),
                     res.run_dir.c_str(), run_log == log ? "" : (", output in " + run_log_path).c_str());
        std::fflush(log);
      }
      try {
        res.exit_code = runScenario(so, run_log, run_log, stop);
      } catch (const std::exception& e) {
        std::fprintf(run_log, "mcq_campaign: run '%s' could not start: %s\n", run.label.c_str(), e.what());
        res.exit_code = tool::kExitRuntimeFailure;
      }
      if (run_log != log) {
        std::fclose(run_log);
        std::lock_guard<std::mutex> lock(log_mutex);
        std::fprintf(log, "mcq_campaign: run '%s' ended, exit %d\n", run.label.c_str(), res.exit_code);
        std::fflush(log);
      }
    }
    const std::string summary = (fs::path(res.run_dir) / "summary.txt").string();
    res.outcome = summaryValue(summary, "outcome");
    res.verdict = summaryValue(summary, "verdict");
  };
  // `jobs` workers take the runs in the campaign's order.
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < c.runs.size();) fly(i);
  };
  std::vector<std::thread> pool;
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(o.jobs), c.runs.size());
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  int first_failure = 0;
  for (const auto& r : results)
    if (r.exit_code > 0 && first_failure == 0) first_failure = r.exit_code;

  // Compare every run that left a record (a failed run is still worth seeing
  // next to the others) and every baseline.
  std::vector<RunSpec> specs;
  for (const auto& r : results)
    if (hasRecord(r.run_dir)) specs.push_back({r.run_dir, r.label});
  for (const auto& b : c.baselines) specs.push_back({b.run, b.label});
  std::string comparison_note;
  int rc = first_failure;
  if (specs.empty()) {
    comparison_note = "no run left a record: nothing to compare";
    if (rc == 0) rc = 1;
  } else {
    try {
      ReportConfig cfg;
      cfg.title = "MCQ campaign " + c.name + (c.description.empty() ? "" : ": " + c.description);
      const auto cmp = buildComparison(specs, (fs::path(out_dir) / "comparison").string(), cfg);
      std::fputs(metricsMarkdown(cmp.metrics, {}).c_str(), out);
      comparison_note = cmp.html_path.empty() ? "tables only, figures failed: " + cmp.figures_error : cmp.html_path;
      if (cmp.html_path.empty() && rc == 0) rc = 1;
    } catch (const std::exception& e) {
      comparison_note = std::string("comparison failed: ") + e.what();
      if (rc == 0) rc = 1;
    }
  }

  std::ostringstream s;
  s << "campaign: " << c.name << "\ncampaign_file: " << o.campaign_path << "\n";
  for (const auto& r : results)
    s << "run " << r.label << ": " << (r.kept ? "kept, " : "") << "exit "
      << (r.exit_code < 0 ? std::string("not flown") : std::to_string(r.exit_code))
      << ", outcome " << (r.outcome.empty() ? "?" : r.outcome)
      << (r.verdict.empty() ? "" : ", verdict " + r.verdict) << ", " << r.run_dir << "\n";
  for (const auto& b : c.baselines) s << "baseline " << b.label << ": " << b.run << "\n";
  s << "comparison: " << comparison_note << "\n";
  std::ofstream(fs::path(out_dir) / "campaign.txt") << s.str();
  std::fputs(s.str().c_str(), out);
  return rc;
}

}  // namespace mcq::ground::app
