#pragma once
// Internal helper (not for other components): reads the keys of one YAML
// mapping with type checks, records the line of each field and reports
// unknown and duplicate keys. Keeps yaml-cpp out of the public headers:
// only this header and the .cpp files include it.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "plan/plan_error.hpp"

namespace mcq::ground::detail {

struct Report {
  std::vector<Issue> issues;
  std::map<std::string, int> lines;  // field -> 1-based line
  void add(const std::string& field, const std::string& msg, int line) {
    issues.push_back({field, msg, line});
  }
};

// Checks size and bytes, then parses; on failure adds issues (field "file" or
// "yaml") and returns nullopt. Never throws.
std::optional<YAML::Node> parseDocument(const std::string& text, Report& report);

// Reads a whole file within kMaxYamlBytes; adds a "file" issue on failure.
std::optional<std::string> readSmallFile(const std::string& path, Report& report);

class MapReader {
 public:
  // prefix: "" for the top level, "exploration" for a nested map, ...
  MapReader(const YAML::Node& map, std::string prefix, Report& report);

  bool has(const char* key) const;
  void number(const char* key, double& out, bool required = false);
  void integer(const char* key, long long& out, long long lo, long long hi, bool required = false);
  void boolean(const char* key, bool& out, bool required = false);
  void text(const char* key, std::string& out, bool required = false);
  void vec3(const char* key, Eigen::Vector3d& out, bool required = false);
  // A list of texts, e.g. [failsafe, homing].
  void texts(const char* key, std::vector<std::string>& out, bool required = false);
  // Accepts the key without reading it (another parser owns its value);
  // returns whether it is present.
  bool accept(const char* key);
  // A nested mapping; nullopt if absent (or wrong type: then an issue is added).
  std::optional<MapReader> child(const char* key, bool required = false);
  // A list of mappings (e.g. a campaign's runs): one reader per element,
  // prefixed "key[i]"; an element that is not a mapping is an issue.
  std::vector<MapReader> children(const char* key, bool required = false);
  // Records the value line under another field name (e.g. fov_h_deg -> fov_h_rad).
  void alias(const char* key, const std::string& field);
  // Unknown and duplicate keys -> issues. Call once after reading.
  void finish();

  int line() const { return line_; }

 private:
  std::string field(const char* key) const;
  // The value node of key, or nullopt (adds "missing" issue if required).
  std::optional<YAML::Node> value(const char* key, bool required);

  YAML::Node map_;
  std::string prefix_;
  Report& report_;
  std::set<std::string> known_;
  int line_ = -1;
};

}  // namespace mcq::ground::detail
