#include "plan/campaign_yaml.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>

#include "mission/plan.hpp"
#include "mission/validate.hpp"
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

std::string matrixRunLabel(const std::string& strategy, const std::string& world,
                           const std::optional<std::uint64_t>& seed, const std::optional<double>& budget_s) {
  std::string label;
  auto part = [&](const std::string& p) { label += (label.empty() ? "" : "__") + p; };
  if (!strategy.empty()) part(strategy);
  if (!world.empty()) part(world);
  if (seed) part("s" + std::to_string(*seed));
  if (budget_s) {
    char b[32];
    std::snprintf(b, sizeof b, "%gs", *budget_s);
    part(b);
  }
  return label.empty() ? "run" : label;
}

namespace {

struct MatrixWorld {
  std::string label, world;
};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A list of texts read as numbers: each element checked, an issue naming it.
template <typename T>
std::vector<T> numbersOf(const std::vector<std::string>& texts, const std::string& field, double lo, double hi,
                         bool integral, int line, detail::Report& report) {
  std::vector<T> out;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    char* end = nullptr;
    const double v = std::strtod(texts[i].c_str(), &end);
    if (end == texts[i].c_str() || *end != '\0' || !std::isfinite(v) || (integral && v != std::floor(v))) {
      report.add(f, std::string("expected ") + (integral ? "an integer" : "a number") + ", got '" + texts[i] + "'",
                 line);
    } else if (v < lo || v > hi || (!integral && v <= 0.0)) {
      report.add(f, "must be in " + std::string(integral ? "[" : "(") + num(lo) + ", " +
                        num(hi) + "], got " + texts[i], line);
    } else {
      out.push_back(static_cast<T>(v));
    }
  }
  return out;
}

// matrix: {scenario, flight_config?, strategies?, worlds?, seeds?, budgets_s?}
// -> one run per element of the product, in the order strategy, world,
// budget, seed (a configuration's seeds side by side).
void readMatrix(detail::MapReader& m, const std::string& dir, const std::string& root_dir, Campaign& c,
                std::set<std::string>& labels, detail::Report& report) {
  const int line = m.line();
  auto lineOf = [&](const std::string& f) {
    const auto it = report.lines.find(f);
    return it == report.lines.end() ? line : it->second;
  };
  std::string scenario, flight_config;
  m.text("scenario", scenario, true);
  m.text("flight_config", flight_config);
  std::vector<std::string> strategies, seed_texts, budget_texts;
  m.texts("strategies", strategies);
  m.texts("seeds", seed_texts);
  m.texts("budgets_s", budget_texts);
  std::vector<MatrixWorld> worlds;
  auto world_maps = m.children("worlds");
  for (std::size_t i = 0; i < world_maps.size(); ++i) {
    MatrixWorld w;
    const std::string p = "matrix.worlds[" + std::to_string(i) + "]";
    world_maps[i].text("label", w.label, true);
    world_maps[i].text("world", w.world, true);
    world_maps[i].finish();
    if (!w.label.empty() && (!validRunLabel(w.label) || w.label.find("__") != std::string::npos))
      report.add(p + ".label", "'" + w.label + "' is not a world label (letters, digits, '-', '_', '.'; no '__')",
                 world_maps[i].line());
    w.world = detail::resolvePath(p + ".world", w.world, dir, root_dir, true, report);
    worlds.push_back(std::move(w));
  }
  m.finish();
  for (std::size_t i = 0; i < strategies.size(); ++i)
    if (!mission::knownStrategy(strategies[i]))
      report.add("matrix.strategies[" + std::to_string(i) + "]",
                 std::string("must be ") + mission::kStrategyIncremental + ", " + mission::kStrategyNearest + " or " +
                     mission::kStrategyGraph + ", got '" + strategies[i] + "'",
                 lineOf("matrix.strategies"));
  const auto seeds = numbersOf<std::uint64_t>(seed_texts, "matrix.seeds", 0.0, 9.0e15, true, lineOf("matrix.seeds"), report);
  const auto budgets = numbersOf<double>(budget_texts, "matrix.budgets_s", 0.0, mission::kMaxTimeBudget_s, false,
                                         lineOf("matrix.budgets_s"), report);
  scenario = detail::resolvePath("matrix.scenario", scenario, dir, root_dir, true, report);
  flight_config = detail::resolvePath("matrix.flight_config", flight_config, dir, root_dir, true, report);
  if (!report.issues.empty()) return;
  // An absent axis is one element: the scenario's own value.
  std::vector<std::string> st = strategies.empty() ? std::vector<std::string>{""} : strategies;
  std::vector<MatrixWorld> wo = worlds.empty() ? std::vector<MatrixWorld>{{}} : worlds;
  std::vector<std::optional<std::uint64_t>> se{std::nullopt};
  if (!seeds.empty()) se.assign(seeds.begin(), seeds.end());
  std::vector<std::optional<double>> bu{std::nullopt};
  if (!budgets.empty()) bu.assign(budgets.begin(), budgets.end());
  const std::size_t total = st.size() * wo.size() * se.size() * bu.size() + c.runs.size();
  if (total > kMaxCampaignRuns) {
    report.add("matrix", "at most " + std::to_string(kMaxCampaignRuns) + " runs in a campaign, got " +
                             std::to_string(total), line);
    return;
  }
  for (const auto& s : st)
    for (const auto& w : wo)
      for (const auto& b : bu)
        for (const auto& seed : se) {
          CampaignRun r;
          r.label = matrixRunLabel(s, w.label, seed, b);
          r.configuration = matrixRunLabel(s, w.label, std::nullopt, b);
          r.scenario = scenario;
          r.seed = seed;
          r.world = w.world;
          r.flight_config = flight_config;
          r.strategy = s;
          r.time_budget_s = b;
          if (!validRunLabel(r.label))
            report.add("matrix", "run label '" + r.label + "' is too long (at most 64 characters): shorten a world label",
                       line);
          else if (!labels.insert(r.label).second)
            report.add("matrix", "duplicate run label '" + r.label + "' (a repeated seed, budget, world or strategy?)",
                       line);
          c.runs.push_back(std::move(r));
        }
}

}  // namespace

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
      auto runs = top.children("runs");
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
        if (m.has("time_budget_s")) {
          double b = 0.0;
          m.number("time_budget_s", b);
          if (!(b > 0.0 && b <= mission::kMaxTimeBudget_s))
            report.add(p + ".time_budget_s", "must be in (0, " + num(mission::kMaxTimeBudget_s) + "] s, got " + num(b),
                       line(p + ".time_budget_s"));
          r.time_budget_s = b;
        }
        m.text("configuration", r.configuration);
        if (r.configuration.empty()) r.configuration = r.label;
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
      if (auto mx = top.child("matrix")) readMatrix(*mx, dir, root_dir, c, labels, report);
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
      if (report.issues.empty() && c.runs.empty())
        report.add("runs", "must list at least one run (runs: or matrix:)", line("runs"));
      if (report.issues.empty() && c.runs.size() > kMaxCampaignRuns)
        report.add("runs", "at most " + std::to_string(kMaxCampaignRuns) + " runs, got " + std::to_string(c.runs.size()),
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
