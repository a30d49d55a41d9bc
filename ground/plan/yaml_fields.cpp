#include "plan/yaml_fields.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace mcq::ground {

namespace {

// Counts documents without building them (events are ignored).
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};
std::string describeIssues(const std::string& source, const std::vector<Issue>& issues) {
  std::string s = source + ": " + std::to_string(issues.size()) + " issue(s): ";
  s += mission::formatIssues(issues);
  return s;
}
}  // namespace

std::string issueLines(const PlanError& e) {
  std::string s;
  for (const auto& i : e.issues()) {
    s += "  " + i.field;
    if (i.line > 0) s += " (line " + std::to_string(i.line) + ")";
    s += ": " + i.message + "\n";
  }
  return s;
}

PlanError::PlanError(const std::string& source, std::vector<Issue> issues)
    : std::runtime_error(describeIssues(source, issues)),
      source_(source),
      issues_(std::move(issues)) {}

}  // namespace mcq::ground

namespace mcq::ground::detail {

namespace {

int lineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? -1 : m.line + 1;
}

const char* typeName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined node";
  }
}

std::string quoteShort(const std::string& s) {
  std::string q = s.size() > 40 ? s.substr(0, 40) + "..." : s;
  return "'" + q + "'";
}

// Offset of the first byte that breaks UTF-8, or npos.
std::size_t firstInvalidUtf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : 99;
    if (n == 99 || (n == 1 && c < 0xc2) || i + n >= s.size()) return i;
    for (std::size_t k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return i;
    i += n + 1;
  }
  return std::string::npos;
}

}  // namespace

std::optional<std::string> readSmallFile(const std::string& path, Report& report) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    report.add("file", "cannot open '" + path + "': " + std::strerror(errno), -1);
    return std::nullopt;
  }
  std::string text;
  char buf[65536];
  while (f) {
    f.read(buf, sizeof buf);
    text.append(buf, static_cast<std::size_t>(f.gcount()));
    if (text.size() > kMaxYamlBytes) {
      report.add("file", "'" + path + "' is larger than the limit of " +
                             std::to_string(kMaxYamlBytes) + " bytes",
                 -1);
      return std::nullopt;
    }
  }
  if (f.bad()) {
    report.add("file", "read error on '" + path + "'", -1);
    return std::nullopt;
  }
  return text;
}

std::optional<YAML::Node> parseDocument(const std::string& text, Report& report) {
  if (text.size() > kMaxYamlBytes) {
    report.add("file", "is " + std::to_string(text.size()) + " bytes, larger than the limit of " +
                           std::to_string(kMaxYamlBytes) + " bytes",
               -1);
    return std::nullopt;
  }
  // Plan files are text: refuse control bytes (NUL, ESC, ...) before yaml-cpp sees them.
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    if ((c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", c);
      report.add("file", std::string("binary data (byte ") + hex + " at offset " +
                             std::to_string(i) + "): not a YAML text file",
                 line);
      return std::nullopt;
    }
  }
  const std::size_t bad = firstInvalidUtf8(text);
  if (bad != std::string::npos) {
    report.add("file", "binary data (invalid UTF-8 at offset " + std::to_string(bad) +
                           "): not a YAML text file",
               1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(bad), '\n')));
    return std::nullopt;
  }
  YAML::Node root;
  try {
    // Not YAML::LoadAll: on some malformed texts its document loop never
    // ends and fills the memory (found by tests/fuzz). At most two documents
    // are looked for, then the first one is loaded.
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    int docs = 0;
    while (docs < 2 && parser.HandleNextDocument(counter)) ++docs;
    if (docs > 1) {
      report.add("file", "holds two or more YAML documents, expected one", -1);
      return std::nullopt;
    }
    if (docs == 1) root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    report.add("yaml", "syntax error: " + e.msg, e.mark.is_null() ? -1 : e.mark.line + 1);
    return std::nullopt;
  } catch (const std::exception& e) {
    report.add("yaml", std::string("cannot parse: ") + e.what(), -1);
    return std::nullopt;
  }
  if (root.IsNull() || !root.IsDefined()) {
    report.add("file", "is empty (no YAML document)", -1);
    return std::nullopt;
  }
  if (!root.IsMap()) {
    report.add("file", std::string("top level must be a mapping of keys, got ") + typeName(root),
               lineOf(root));
    return std::nullopt;
  }
  return root;
}

MapReader::MapReader(const YAML::Node& map, std::string prefix, Report& report)
    : map_(map), prefix_(std::move(prefix)), report_(report), line_(lineOf(map)) {}

std::string MapReader::field(const char* key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + key;
}

bool MapReader::has(const char* key) const {
  for (auto it = map_.begin(); it != map_.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return true;
  return false;
}

std::optional<YAML::Node> MapReader::value(const char* key, bool required) {
  known_.insert(key);
  for (auto it = map_.begin(); it != map_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      report_.lines[field(key)] = lineOf(it->first);
      return it->second;
    }
  }
  if (required) report_.add(field(key), "is required but missing", line_);
  return std::nullopt;
}

void MapReader::alias(const char* key, const std::string& f) {
  for (auto it = map_.begin(); it != map_.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) report_.lines[f] = lineOf(it->first);
}

void MapReader::number(const char* key, double& out, bool required) {
  const auto v = value(key, required);
  if (!v) return;
  if (!v->IsScalar()) {
    report_.add(field(key), std::string("expected a number, got ") + typeName(*v), lineOf(*v));
    return;
  }
  double d = 0.0;
  if (!YAML::convert<double>::decode(*v, d)) {
    report_.add(field(key), "expected a number, got " + quoteShort(v->Scalar()), lineOf(*v));
    return;
  }
  out = d;
}

void MapReader::integer(const char* key, long long& out, long long lo, long long hi,
                        bool required) {
  const auto v = value(key, required);
  if (!v) return;
  if (!v->IsScalar()) {
    report_.add(field(key), std::string("expected an integer, got ") + typeName(*v), lineOf(*v));
    return;
  }
  long long i = 0;
  if (!YAML::convert<long long>::decode(*v, i)) {
    report_.add(field(key), "expected an integer, got " + quoteShort(v->Scalar()), lineOf(*v));
    return;
  }
  if (i < lo || i > hi) {
    report_.add(field(key),
                "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                    std::to_string(i),
                lineOf(*v));
    return;
  }
  out = i;
}

void MapReader::boolean(const char* key, bool& out, bool required) {
  const auto v = value(key, required);
  if (!v) return;
  bool b = false;
  if (!v->IsScalar() || !YAML::convert<bool>::decode(*v, b)) {
    report_.add(field(key),
                "expected true or false, got " +
                    (v->IsScalar() ? quoteShort(v->Scalar()) : std::string(typeName(*v))),
                lineOf(*v));
    return;
  }
  out = b;
}

void MapReader::text(const char* key, std::string& out, bool required) {
  const auto v = value(key, required);
  if (!v) return;
  if (!v->IsScalar()) {
    report_.add(field(key), std::string("expected a text, got ") + typeName(*v), lineOf(*v));
    return;
  }
  out = v->Scalar();
}

void MapReader::texts(const char* key, std::vector<std::string>& out, bool required) {
  const auto v = value(key, required);
  if (!v) return;
  if (!v->IsSequence()) {
    report_.add(field(key), std::string("expected a list of texts, got ") + typeName(*v), lineOf(*v));
    return;
  }
  out.clear();
  for (std::size_t i = 0; i < v->size(); ++i) {
    const YAML::Node e = (*v)[i];
    if (!e.IsScalar() || e.Scalar().empty()) {
      report_.add(field(key) + "[" + std::to_string(i) + "]", std::string("expected a text, got ") + typeName(e),
                  lineOf(e));
      continue;
    }
    out.push_back(e.Scalar());
  }
}

bool MapReader::accept(const char* key) { return value(key, false).has_value(); }

void MapReader::vec3(const char* key, Eigen::Vector3d& out, bool required) {
  const auto v = value(key, required);
  if (!v) return;
  if (!v->IsSequence() || v->size() != 3) {
    report_.add(field(key),
                v->IsSequence() ? "expected a list of 3 numbers [x, y, z], got " +
                                      std::to_string(v->size()) + " elements"
                                : std::string("expected a list of 3 numbers [x, y, z], got ") +
                                      typeName(*v),
                lineOf(*v));
    return;
  }
  Eigen::Vector3d r;
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node e = (*v)[i];
    double d = 0.0;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, d)) {
      report_.add(field(key), "element " + std::to_string(i) + " is not a number", lineOf(e));
      return;
    }
    r[static_cast<Eigen::Index>(i)] = d;
  }
  out = r;
}

std::optional<MapReader> MapReader::child(const char* key, bool required) {
  const auto v = value(key, required);
  if (!v) return std::nullopt;
  if (!v->IsMap()) {
    report_.add(field(key), std::string("expected a mapping of keys, got ") + typeName(*v),
                lineOf(*v));
    return std::nullopt;
  }
  return MapReader(*v, field(key), report_);
}

std::vector<MapReader> MapReader::children(const char* key, bool required) {
  std::vector<MapReader> out;
  const auto v = value(key, required);
  if (!v) return out;
  if (!v->IsSequence()) {
    report_.add(field(key), std::string("expected a list of mappings, got ") + typeName(*v), lineOf(*v));
    return out;
  }
  for (std::size_t i = 0; i < v->size(); ++i) {
    const YAML::Node e = (*v)[i];
    const std::string name = field(key) + "[" + std::to_string(i) + "]";
    if (!e.IsMap()) {
      report_.add(name, std::string("expected a mapping of keys, got ") + typeName(e), lineOf(e));
      continue;
    }
    out.emplace_back(e, name, report_);
  }
  return out;
}

void MapReader::finish() {
  std::set<std::string> seen;
  for (auto it = map_.begin(); it != map_.end(); ++it) {
    const YAML::Node k = it->first;  // a copy: the iterator yields a temporary pair
    if (!k.IsScalar()) {
      report_.add(prefix_.empty() ? "file" : prefix_, "keys must be plain names", lineOf(k));
      continue;
    }
    const std::string name = k.Scalar();
    if (!seen.insert(name).second) {
      report_.add(field(name.c_str()), "duplicate key", lineOf(k));
    } else if (known_.count(name) == 0) {
      report_.add(field(name.c_str()), "unknown key '" + name + "'", lineOf(k));
    }
  }
}

}  // namespace mcq::ground::detail
