#include "app/campaign_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "plan/campaign_yaml.hpp"
#include "report/comparison.hpp"
#include "report/configuration_stats.hpp"
#include "report/csv_reader.hpp"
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

// A run that ended cleanly or passed its checks (its summary.txt says so).
bool runPassed(const std::string& summary_txt) {
  return summaryValue(summary_txt, "clean_end") == "yes" || summaryValue(summary_txt, "verdict").rfind("PASS", 0) == 0;
}

nlohmann::json numberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// campaign.json: what a script needs to use the campaign without parsing the
// text files (docs/campaigns.md): every run with its axes, exit, outcome and
// figures, and each configuration's statistics over its runs.
void writeCampaignJson(const std::string& path, const Campaign& c, const std::vector<CampaignRunResult>& results,
                       const ComparisonResult& cmp, const std::string& comparison_note) {
  using nlohmann::json;
  CsvTable table;
  if (!cmp.csv_path.empty()) table = readCsvFile(cmp.csv_path);
  const auto label_col = table.column("label");
  auto figuresOf = [&](const std::string& label) {
    json f = json::object();
    if (!label_col) return f;
    for (const auto& row : table.rows) {
      if (row[*label_col] != label) continue;
      for (std::size_t i = 0; i < table.header.size() && i < row.size(); ++i) {
        if (table.header[i] == "label" || table.header[i] == "source") continue;
        char* end = nullptr;
        const double v = std::strtod(row[i].c_str(), &end);
        f[table.header[i]] = (end != row[i].c_str() && *end == '\0') ? numberOrNull(v) : json(nullptr);
      }
    }
    return f;
  };
  json j;
  j["campaign"] = c.name;
  j["description"] = c.description;
  j["runs"] = json::array();
  std::vector<std::string> configuration_of_row;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    const auto& run = c.runs[i];
    json e{{"label", r.label},
           {"configuration", r.configuration},
           {"scenario", run.scenario},
           {"strategy", run.strategy.empty() ? json(nullptr) : json(run.strategy)},
           {"world", run.world.empty() ? json(nullptr) : json(run.world)},
           {"seed", run.seed ? json(*run.seed) : json(nullptr)},
           {"time_budget_s", run.time_budget_s ? json(*run.time_budget_s) : json(nullptr)},
           {"run_dir", r.run_dir},
           {"exit_code", r.exit_code < 0 ? json(nullptr) : json(r.exit_code)},
           {"kept", r.kept},
           {"outcome", r.outcome},
           {"verdict", r.verdict},
           {"figures", figuresOf(r.label)}};
    j["runs"].push_back(std::move(e));
  }
  // Statistics over the runs that left a record, per configuration.
  if (label_col) {
    for (const auto& row : table.rows) {
      std::string conf = row[*label_col];
      for (const auto& r : results)
        if (r.label == row[*label_col]) conf = r.configuration;
      configuration_of_row.push_back(conf);
    }
  }
  j["configurations"] = json::array();
  if (label_col)
    for (const auto& st : configurationStats(table, configuration_of_row)) {
      json figs = json::object();
      for (const auto& f : st.figures)
        figs[f.name] = {{"n", f.n}, {"mean", numberOrNull(f.mean)}, {"std", numberOrNull(f.stddev)},
                        {"min", numberOrNull(f.min)}, {"max", numberOrNull(f.max)}};
      j["configurations"].push_back({{"configuration", st.configuration}, {"runs", st.runs}, {"figures", figs}});
    }
  j["comparison"] = comparison_note;
  std::ofstream f(path + ".tmp");
  f << j.dump(2) << "\n";
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path);
  fs::rename(path + ".tmp", path);
}

}  // namespace

int runCampaign(const CampaignOptions& o, std::FILE* out, std::FILE* log, const std::atomic<bool>& stop) {
  const Campaign c = loadCampaignYaml(o.campaign_path);  // throws ScenarioError
  for (const auto& l : o.only) {
    bool found = false;
    for (const auto& r : c.runs) found = found || r.label == l;
    if (!found) throw std::runtime_error("--only " + l + ": the campaign has no run of that label");
  }
  if (o.jobs < 1) throw tool::BadInputError("--jobs must be at least 1");
  if (o.task && *o.task >= c.runs.size())
    throw tool::BadInputError("--task " + std::to_string(*o.task) + ": the campaign has " +
                              std::to_string(c.runs.size()) + " runs (0 to " + std::to_string(c.runs.size() - 1) + ")");
  if (o.task && o.compare_only) throw tool::BadInputError("--task flies one run, --compare-only none: not both");
  if (o.task && o.out_dir.empty()) throw tool::BadInputError("--task needs --out (the campaign's folder)");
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
    res.configuration = run.configuration.empty() ? run.label : run.configuration;
    res.run_dir = (fs::path(out_dir) / run.label).string();
    const bool selected = !o.compare_only && (!o.task || *o.task == i) &&
                          (o.only.empty() || std::find(o.only.begin(), o.only.end(), run.label) != o.only.end());
    const std::string earlier = (fs::path(res.run_dir) / "summary.txt").string();
    if (selected && o.resume && !summaryValue(earlier, "outcome").empty()) {
      res.kept = true;
      res.exit_code = runPassed(earlier) ? tool::kExitOk : tool::kExitCheckFailed;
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
      if (run.time_budget_s) so.time_budget_s = run.time_budget_s;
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
  if (o.task) {
    fly(*o.task);
    return results[*o.task].exit_code < 0 ? tool::kExitRuntimeFailure : results[*o.task].exit_code;
  }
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
  if (o.compare_only)  // nothing was flown: a run without a verdict is one that failed or never ran
    for (auto& r : results) {
      const std::string summary = (fs::path(r.run_dir) / "summary.txt").string();
      if (r.outcome.empty()) {
        if (first_failure == 0) first_failure = tool::kExitRuntimeFailure;
        continue;
      }
      r.kept = true;
      const bool passed = runPassed(summary);
      r.exit_code = passed ? tool::kExitOk : tool::kExitCheckFailed;
      if (!passed && first_failure == 0) first_failure = tool::kExitCheckFailed;
    }

  // Compare every run that left a record (a failed run is still worth seeing
  // next to the others) and every baseline.
  std::vector<RunSpec> specs;
  for (const auto& r : results)
    if (hasRecord(r.run_dir)) specs.push_back({r.run_dir, r.label, r.configuration});
  for (const auto& b : c.baselines) specs.push_back({b.run, b.label, ""});
  std::string comparison_note;
  int rc = first_failure;
  ComparisonResult cmp;
  if (specs.empty()) {
    comparison_note = "no run left a record: nothing to compare";
    if (rc == 0) rc = 1;
  } else {
    try {
      ReportConfig cfg;
      cfg.title = "MCQ campaign " + c.name + (c.description.empty() ? "" : ": " + c.description);
      cmp = buildComparison(specs, (fs::path(out_dir) / "comparison").string(), cfg);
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
  writeCampaignJson((fs::path(out_dir) / "campaign.json").string(), c, results, cmp, comparison_note);
  std::fputs(s.str().c_str(), out);
  return rc;
}

}  // namespace mcq::ground::app
