#include "plan/campaign_yaml.hpp"

#include <cctype>
#include <filesystem>
#include <limits>
#include <set>

#include "mission/plan.hpp"
#include "plan/path_resolve.hpp"
#include "plan/yaml_fields.hpp"

namespace mcq::ground {

namespace fs = std::filesystem;

bool validRunLabel(const std::string& label) {
  if (label.empty() || label.size() > 64 || label == "." || label == ".." || label == "comparison") return false;
  for (char c : label)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return true;
}

namespace {
constexpr std::size_t kMaxRuns = 50;
}

Campaign parseCampaignYaml(const std::string& text, const std::string& dir, const std::string& source,
                           const std::string& repo_root) {
  detail::Report report;
  Campaign c;
  auto line = [&](const std::string& f) {
    const auto it = report.lines.find(f);
    return it == report.lines.end() ? -1 : it->second;
  };
  std::set<std::string> labels;
  auto label = [&](detail::MapReader& m, const std::string& prefix, std::string& out) {
    m.text("label", out, true);
    if (out.empty()) return;
    if (!validRunLabel(out))
      report.add(prefix + ".label",
                 "'" + out + "' is not a run label (letters, digits, '-', '_', '.'; at most 64; not 'comparison')",
                 line(prefix + ".label"));
    else if (!labels.insert(out).second)
      report.add(prefix + ".label", "duplicate label '" + out + "'", line(prefix + ".label"));
  };
  try {
    const auto root = detail::parseDocument(text, report);
    if (root) {
      detail::MapReader top(*root, "", report);
      top.text("campaign", c.name, true);
      top.text("description", c.description);
      const std::string root_dir = detail::findRepoRoot(dir, repo_root);
      auto runs = top.children("runs", true);
      for (std::size_t i = 0; i < runs.size(); ++i) {
        auto& m = runs[i];
        const std::string p = "runs[" + std::to_string(i) + "]";
        CampaignRun r;
        label(m, p, r.label);
        m.text("scenario", r.scenario, true);
        if (m.has("seed")) {
          long long seed = 0;
          m.integer("seed", seed, 0, std::numeric_limits<long long>::max());
          r.seed = static_cast<std::uint64_t>(seed);
        }
        m.text("world", r.world);
        m.text("flight_config", r.flight_config);
        m.text("strategy", r.strategy);
        if (!r.strategy.empty() && !mission::knownStrategy(r.strategy))
          report.add(p + ".strategy",
                     std::string("must be ") + mission::kStrategyIncremental + ", " + mission::kStrategyNearest + " or " +
                         mission::kStrategyGraph + ", got '" + r.strategy + "'",
                     m.line());
        m.finish();
        r.scenario = detail::resolvePath(p + ".scenario", r.scenario, dir, root_dir, true, report);
        r.world = detail::resolvePath(p + ".world", r.world, dir, root_dir, true, report);
        r.flight_config = detail::resolvePath(p + ".flight_config", r.flight_config, dir, root_dir, true, report);
        c.runs.push_back(std::move(r));
      }
      auto bases = top.children("baselines");
      for (std::size_t i = 0; i < bases.size(); ++i) {
        auto& m = bases[i];
        const std::string p = "baselines[" + std::to_string(i) + "]";
        CampaignBaseline b;
        label(m, p, b.label);
        m.text("run", b.run, true);
        m.finish();
        b.run = detail::resolvePath(p + ".run", b.run, dir, root_dir, true, report, true);
        c.baselines.push_back(std::move(b));
      }
      top.finish();
      if (report.issues.empty() && c.runs.empty()) report.add("runs", "must list at least one run", line("runs"));
      if (c.runs.size() > kMaxRuns)
        report.add("runs", "at most " + std::to_string(kMaxRuns) + " runs, got " + std::to_string(c.runs.size()),
                   line("runs"));
    }
  } catch (const std::exception& e) {
    report.add("yaml", std::string("cannot read document: ") + e.what(), -1);
  }
  if (!report.issues.empty()) throw ScenarioError(source, std::move(report.issues));
  return c;
}

Campaign loadCampaignYaml(const std::string& path, const std::string& repo_root) {
  detail::Report report;
  const auto text = detail::readSmallFile(path, report);
  if (!text) throw ScenarioError(path, std::move(report.issues));
  return parseCampaignYaml(*text, fs::path(path).parent_path().string(), path, repo_root);
}

}  // namespace mcq::ground
