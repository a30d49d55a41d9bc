#pragma once
// The error thrown for a bad plan or scenario file: every issue found, each
// naming the field (dotted path, e.g. "exploration.n_neighbours") and the line.
#include <stdexcept>
#include <string>
#include <vector>

#include "mission/validate.hpp"

namespace mcq::ground {

using Issue = mission::PlanIssue;

class PlanError : public std::runtime_error {
 public:
  PlanError(const std::string& source, std::vector<Issue> issues);
  const std::vector<Issue>& issues() const { return issues_; }
  const std::string& source() const { return source_; }  // file path or "<text>"

 private:
  std::string source_;
  std::vector<Issue> issues_;
};

// Same shape, for scenario files.
class ScenarioError : public PlanError {
 public:
  using PlanError::PlanError;
};

// One line per issue, "  field (line N): message\n" ("  field: message" when
// the line is unknown): what the command-line tools print.
std::string issueLines(const PlanError& error);

// Files larger than this are refused before parsing.
constexpr std::size_t kMaxYamlBytes = 1u << 20;

}  // namespace mcq::ground
