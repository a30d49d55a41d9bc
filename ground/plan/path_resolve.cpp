#include "plan/path_resolve.hpp"

#include <filesystem>
#include <vector>

#ifndef MCQ_GROUND_REPO_ROOT
#define MCQ_GROUND_REPO_ROOT ""
#endif

namespace mcq::ground::detail {

namespace fs = std::filesystem;

std::string findRepoRoot(const std::string& file_dir, const std::string& repo_root) {
  if (!repo_root.empty()) return repo_root;
  std::error_code ec;
  fs::path p = fs::absolute(file_dir.empty() ? "." : file_dir, ec);
  for (; !ec && !p.empty(); p = p.parent_path()) {
    if (fs::is_directory(p / "ground", ec) && fs::is_directory(p / "simulator", ec)) return p.string();
    if (p == p.parent_path()) break;
  }
  return MCQ_GROUND_REPO_ROOT;
}

std::string resolvePath(const std::string& field, const std::string& value, const std::string& file_dir,
                        const std::string& repo_root, bool require_file, Report& report,
                        bool allow_directory) {
  if (value.empty()) return value;
  const fs::path v(value);
  std::vector<fs::path> candidates;
  if (v.is_absolute()) {
    candidates.push_back(v);
  } else {
    candidates.push_back(fs::path(file_dir.empty() ? "." : file_dir) / v);
    if (!repo_root.empty()) candidates.push_back(fs::path(repo_root) / v);
  }
  std::error_code ec;
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec) || (allow_directory && fs::is_directory(c, ec)))
      return c.lexically_normal().string();
  if (require_file) {
    std::string tried;
    for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
    const auto it = report.lines.find(field);
    report.add(field, "file '" + value + "' not found (looked at " + tried + ")",
               it == report.lines.end() ? -1 : it->second);
    return value;
  }
  return candidates.back().lexically_normal().string();
}

}  // namespace mcq::ground::detail
