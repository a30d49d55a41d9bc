#include "faults/fault_yaml.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace mcq::sim {
namespace {

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& msg, const YAML::Node& at) const {
    const YAML::Mark m = at.Mark();
    throw FaultError(source_ + ": " + msg + (m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : ""));
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail("field '" + field + "' must be a number", n);
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail("field '" + field + "' must be a number, got '" + n.Scalar() + "'", n);
    }
    if (!std::isfinite(v)) fail("field '" + field + "' must be finite", n);
    return v;
  }

  Fault fault(const YAML::Node& n, const std::string& f) const {
    if (!n.IsMap()) fail("'" + f + "' must be a mapping {kind: ..., at_s: ...}", n);
    const YAML::Node kind = n["kind"];
    if (!kind.IsDefined() || !kind.IsScalar()) fail("missing field '" + f + ".kind'", n);
    Fault out;
    std::set<std::string> allowed = {"kind", "at_s", "duration_s"};
    const std::string k = kind.Scalar();
    if (k == "lidar_dropout") {
      out.kind = FaultKind::LidarDropout;
    } else if (k == "state_dropout") {
      out.kind = FaultKind::StateDropout;
    } else if (k == "imu_failure") {
      out.kind = FaultKind::ImuFailure;
    } else if (k == "rotor_degradation") {
      out.kind = FaultKind::RotorDegradation;
      allowed.insert({"rotor", "speed_factor"});
    } else if (k == "battery_cell_loss") {
      out.kind = FaultKind::BatteryCellLoss;
      allowed = {"kind", "at_s", "capacity_fraction"};
    } else {
      fail("field '" + f + ".kind': unknown fault '" + k +
               "' (known: lidar_dropout, state_dropout, imu_failure, rotor_degradation, battery_cell_loss)", kind);
    }
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) fail("unknown field '" + f + "." + key + "' for a " + k + " fault", kv.first);
    }
    const YAML::Node at = n["at_s"];
    if (!at.IsDefined()) fail("missing field '" + f + ".at_s'", n);
    out.at_s = number(at, f + ".at_s");
    if (out.at_s < 0.0) fail("field '" + f + ".at_s' must be >= 0", at);
    if (const YAML::Node d = n["duration_s"]; d.IsDefined()) {
      out.duration_s = number(d, f + ".duration_s");
      if (out.duration_s <= 0.0) fail("field '" + f + ".duration_s' must be > 0", d);
    }
    if (out.kind == FaultKind::RotorDegradation) {
      const YAML::Node r = n["rotor"];
      if (!r.IsDefined()) fail("missing field '" + f + ".rotor'", n);
      const double rv = number(r, f + ".rotor");
      if (rv != std::floor(rv) || rv < 1 || rv > 8) fail("field '" + f + ".rotor' must be an integer 1..8", r);
      out.rotor = static_cast<int>(rv);
      const YAML::Node s = n["speed_factor"];
      if (!s.IsDefined()) fail("missing field '" + f + ".speed_factor'", n);
      out.speed_factor = number(s, f + ".speed_factor");
      if (!(out.speed_factor > 0.0 && out.speed_factor <= 1.0))
        fail("field '" + f + ".speed_factor' must be in (0, 1]", s);
    }
    if (out.kind == FaultKind::BatteryCellLoss) {
      const YAML::Node c = n["capacity_fraction"];
      if (!c.IsDefined()) fail("missing field '" + f + ".capacity_fraction'", n);
      out.capacity_fraction = number(c, f + ".capacity_fraction");
      if (!(out.capacity_fraction > 0.0 && out.capacity_fraction < 1.0))
        fail("field '" + f + ".capacity_fraction' must be in (0, 1)", c);
    }
    return out;
  }

  FaultSchedule parse(const YAML::Node& root) const {
    if (!root.IsDefined() || root.IsNull()) return {};
    if (!root.IsMap()) fail("expected a mapping with a 'faults' list", root);
    const YAML::Node list = root["faults"];
    if (!list.IsDefined() || list.IsNull()) return {};
    if (!list.IsSequence()) fail("field 'faults' must be a list", list);
    std::vector<Fault> faults;
    for (std::size_t i = 0; i < list.size(); ++i) faults.push_back(fault(list[i], "faults[" + std::to_string(i) + "]"));
    return FaultSchedule(std::move(faults));
  }

 private:
  std::string source_;
};

}  // namespace

FaultSchedule parseFaultsYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FaultError(source + ": not valid YAML: " + e.what());
  }
  return Parser(source).parse(root);
}

FaultSchedule loadFaultsYaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FaultError(path + ": cannot read the fault file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseFaultsYaml(ss.str(), path);
}

}  // namespace mcq::sim
