#include "world/world_spec.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "world/cave_model.hpp"

namespace mcq::world {
namespace {

std::string lineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return "";
  return " (line " + std::to_string(m.line + 1) + ")";
}

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& msg, const YAML::Node& at) const {
    throw WorldError(source_ + ": " + msg + lineOf(at));
  }

  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& field) const {
    if (!map.IsMap()) fail("field '" + field + "' expected inside a mapping", map);
    const YAML::Node child = map[key];
    if (!child.IsDefined() || child.IsNull()) fail("missing field '" + field + "'", map);
    return child;
  }

  template <typename T>
  T as(const YAML::Node& n, const std::string& field, const char* type_name) const {
    if (!n.IsScalar()) fail("field '" + field + "' must be " + type_name, n);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail("field '" + field + "' must be " + type_name + ", got '" + n.Scalar() + "'", n);
    }
  }

  double number(const YAML::Node& n, const std::string& field) const {
    const double v = as<double>(n, field, "a number");
    if (!std::isfinite(v)) fail("field '" + field + "' must be finite", n);
    return v;
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& field, std::size_t count) const {
    if (!n.IsSequence() || n.size() != count)
      fail("field '" + field + "' must be a list of " + std::to_string(count) + " numbers", n);
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(n[i], field + "[" + std::to_string(i) + "]"));
    return out;
  }

  WorldSpec parse(const YAML::Node& root) const {
    if (!root.IsDefined() || root.IsNull()) throw WorldError(source_ + ": empty world file");
    if (!root.IsMap()) fail("world file must be a mapping of fields (name, seed, nodes, tubes, ...)", root);
    WorldSpec w;
    w.name = as<std::string>(require(root, "name", "name"), "name", "a string");
    w.seed = as<std::uint64_t>(require(root, "seed", "seed"), "seed", "a non-negative integer");
    const YAML::Node rough = require(root, "roughness", "roughness");
    w.roughness_m = number(rough, "roughness");
    if (w.roughness_m < 0.0) fail("field 'roughness' must be >= 0", rough);
    const YAML::Node nb = require(root, "boulders", "boulders");
    w.boulders = as<int>(nb, "boulders", "an integer");
    if (w.boulders < 0) fail("field 'boulders' must be >= 0", nb);

    const YAML::Node nodes = require(root, "nodes", "nodes");
    if (!nodes.IsSequence() || nodes.size() == 0) fail("field 'nodes' must be a non-empty list", nodes);
    std::set<std::string> ids;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const std::string f = "nodes[" + std::to_string(i) + "]";
      NodeSpec n;
      n.id = as<std::string>(require(nodes[i], "id", f + ".id"), f + ".id", "a string");
      if (!ids.insert(n.id).second) fail("field '" + f + ".id': duplicate node id '" + n.id + "'", nodes[i]);
      const auto p = numbers(require(nodes[i], "pos", f + ".pos"), f + ".pos", 3);
      n.pos_W = Eigen::Vector3d(p[0], p[1], p[2]);
      w.nodes.push_back(n);
    }

    const YAML::Node tubes = require(root, "tubes", "tubes");
    if (!tubes.IsSequence() || tubes.size() == 0) fail("field 'tubes' must be a non-empty list", tubes);
    for (std::size_t i = 0; i < tubes.size(); ++i) {
      const std::string f = "tubes[" + std::to_string(i) + "]";
      TubeSpec t;
      const YAML::Node from = require(tubes[i], "from", f + ".from");
      const YAML::Node to = require(tubes[i], "to", f + ".to");
      t.from = as<std::string>(from, f + ".from", "a node id");
      t.to = as<std::string>(to, f + ".to", "a node id");
      if (!ids.count(t.from)) fail("field '" + f + ".from': unknown node id '" + t.from + "'", from);
      if (!ids.count(t.to)) fail("field '" + f + ".to': unknown node id '" + t.to + "'", to);
      if (t.from == t.to) fail("field '" + f + "': 'from' and 'to' are the same node", tubes[i]);
      const YAML::Node rn = require(tubes[i], "radius", f + ".radius");
      if (rn.IsScalar()) {
        t.radius_from_m = t.radius_to_m = number(rn, f + ".radius");
      } else {
        const auto r = numbers(rn, f + ".radius", 2);
        t.radius_from_m = r[0];
        t.radius_to_m = r[1];
      }
      if (!(t.radius_from_m > 0.0) || !(t.radius_to_m > 0.0))
        fail("field '" + f + ".radius' must be > 0 at both ends", rn);
      w.tubes.push_back(t);
    }

    const YAML::Node sky = require(root, "skylight", "skylight");
    w.skylight = as<std::string>(sky, "skylight", "a node id");
    if (!ids.count(w.skylight)) fail("field 'skylight': unknown node id '" + w.skylight + "'", sky);

    const YAML::Node start = require(root, "start", "start");
    const auto sp = numbers(require(start, "pos", "start.pos"), "start.pos", 3);
    w.start_pos_W = Eigen::Vector3d(sp[0], sp[1], sp[2]);
    w.start_yaw_rad = number(require(start, "yaw", "start.yaw"), "start.yaw");

    try {
      validateWorldSpec(w);
    } catch (const WorldError& e) {
      // Point at the most likely culprit's line.
      const std::string msg = e.what();
      if (msg.find("start") != std::string::npos) fail(msg, start);
      if (msg.find("roughness") != std::string::npos) fail(msg, rough);
      fail(msg, tubes);
    }
    return w;
  }

 private:
  std::string source_;
};

}  // namespace

int WorldSpec::nodeIndex(const std::string& id) const {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

void validateWorldGeometry(const WorldSpec& w) {
  if (w.nodes.empty()) throw WorldError("field 'nodes' must not be empty");
  if (w.tubes.empty()) throw WorldError("field 'tubes' must not be empty");
  if (!(w.roughness_m >= 0.0)) throw WorldError("field 'roughness' must be >= 0");
  if (w.boulders < 0) throw WorldError("field 'boulders' must be >= 0");
  double min_r = 1e300;
  bool sky_used = false;
  for (std::size_t i = 0; i < w.tubes.size(); ++i) {
    const TubeSpec& t = w.tubes[i];
    const std::string f = "tubes[" + std::to_string(i) + "]";
    const int a = w.nodeIndex(t.from), b = w.nodeIndex(t.to);
    if (a < 0) throw WorldError("field '" + f + ".from': unknown node id '" + t.from + "'");
    if (b < 0) throw WorldError("field '" + f + ".to': unknown node id '" + t.to + "'");
    if (!(t.radius_from_m > 0.0) || !(t.radius_to_m > 0.0))
      throw WorldError("field '" + f + ".radius' must be > 0 at both ends");
    const double len = (w.nodes[static_cast<std::size_t>(a)].pos_W - w.nodes[static_cast<std::size_t>(b)].pos_W).norm();
    if (!(len > 1e-6)) throw WorldError("field '" + f + "': tube has zero length");
    min_r = std::min({min_r, t.radius_from_m, t.radius_to_m});
    sky_used = sky_used || t.from == w.skylight || t.to == w.skylight;
  }
  if (w.nodeIndex(w.skylight) < 0) throw WorldError("field 'skylight': unknown node id '" + w.skylight + "'");
  if (!sky_used) throw WorldError("field 'skylight': node '" + w.skylight + "' is not the end of any tube");
  // The mesh builder needs the wall to be a graph over radial lines (noise
  // slope < 1) and well inside the tube.
  if (w.roughness_m > 0.6 || w.roughness_m > 0.5 * min_r)
    throw WorldError("field 'roughness' must be <= 0.6 m and <= half the smallest tube radius");
}

void validateWorldSpec(const WorldSpec& w) {
  validateWorldGeometry(w);
  if (!w.start_pos_W.allFinite()) throw WorldError("field 'start.pos' must be finite");
  if (!std::isfinite(w.start_yaw_rad)) throw WorldError("field 'start.yaw' must be finite");
  // Start inside the tube union (boulders are placed away from it).
  WorldSpec no_boulders = w;
  no_boulders.boulders = 0;
  if (!CaveModel(no_boulders).inTubes(w.start_pos_W)) {
    std::ostringstream os;
    os << "field 'start.pos' (" << w.start_pos_W.transpose() << ") is outside every tube";
    throw WorldError(os.str());
  }
}

WorldSpec parseWorldYaml(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw WorldError(source + ": YAML syntax error: " + e.what());
  }
  return Parser(source).parse(root);
}

WorldSpec loadWorldYaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldError(path + ": cannot open world file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw WorldError(path + ": empty world file");
  return parseWorldYaml(text, path);
}

}  // namespace mcq::world
