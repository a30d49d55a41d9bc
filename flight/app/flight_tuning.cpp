#include "app/flight_tuning.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace mcq::flight {

TuningError::TuningError(const std::string& source, int line, const std::string& field, const std::string& msg)
    : std::runtime_error(source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + field + ": " + msg),
      field_(field),
      line_(line) {}

FlightTuning defaultFlightTuning() {
  FlightTuning t;
  auto& p = t.pipeline;
  // View points sit at the edge of the known space, often within a vehicle
  // radius of a wall: look for a traversable cell a little farther.
  p.planner.snap_radius_m = 2.0;
  // Bounded work per scan: a frontier whose search needs more is set aside
  // (inaccessible until the map around it changes) instead of stalling the
  // pipeline.
  p.planner.max_expansions = 150000;
  // Clearance the planner keeps: the vehicle's bounding sphere (rotor tips,
  // 1.0 m, docs/vehicle.md), plus half a planning cell, since the cost
  // layer's clearance is exact only to that (docs/planner.md, Limits), plus
  // 0.1 m for tracking. The APF does not see a boulder that close below the
  // vehicle (the lidar's +-15 deg). With the bare 1.0 m the demo's path past
  // its take-off boulder came 0.995 m from it. With 1.2 m, on the watertight
  // world, the vehicle grazed that boulder: sphere at 1.00 m,
  // descending at 0.68 m/s between re-position goals (demo, 574 s).
  // 1.3 m and 1.4 m: no contact.
  p.planner.cost.vehicle_radius_m = 1.3;
  return t;
}

namespace {

// One tunable key: where it lives, its range, and a one-line meaning.
struct Field {
  std::string section;
  std::string key;
  std::string doc;
  double lo = 0.0, hi = 0.0;          // inclusive
  bool integer = false;
  bool* flag = nullptr;               // true/false keys
  std::vector<double*> doubles;       // one, or a list of fixed length
  std::function<double()> get_int;    // integer keys
  std::function<void(long long)> set_int;
};

Field named(std::string s, std::string k, double lo, double hi, std::string doc) {
  Field f;
  f.section = std::move(s);
  f.key = std::move(k);
  f.doc = std::move(doc);
  f.lo = lo;
  f.hi = hi;
  return f;
}

Field num(std::string s, std::string k, double& v, double lo, double hi, std::string doc) {
  Field f = named(std::move(s), std::move(k), lo, hi, std::move(doc));
  f.doubles = {&v};
  return f;
}

template <class Int>
Field whole(std::string s, std::string k, Int& v, double lo, double hi, std::string doc) {
  Field f = named(std::move(s), std::move(k), lo, hi, std::move(doc));
  f.integer = true;
  f.get_int = [&v] { return static_cast<double>(v); };
  f.set_int = [&v](long long x) { v = static_cast<Int>(x); };
  return f;
}

Field flag(std::string s, std::string k, bool& v, std::string doc) {
  Field f = named(std::move(s), std::move(k), 0.0, 1.0, std::move(doc));
  f.flag = &v;
  return f;
}

template <class Vec>
Field list(std::string s, std::string k, Vec& v, double lo, double hi, std::string doc) {
  Field f = named(std::move(s), std::move(k), lo, hi, std::move(doc));
  for (Eigen::Index i = 0; i < v.size(); ++i) f.doubles.push_back(&v[i]);
  return f;
}

constexpr double kBig = 1e9;

// Every key, in file order. Ranges are what is physically or numerically
// meaningful; the libraries' own validate() checks the rest.
std::vector<Field> fields(FlightTuning& t) {
  auto& m = t.pipeline.mapper;
  auto& e = t.pipeline.explorer;
  auto& pl = t.pipeline.planner;
  auto& pi = t.pipeline;
  auto& a = t.stack.apf;
  auto& w = t.stack.controller.nmpc.weights;
  auto& b = t.stack.controller.nmpc.bounds;
  return {
      num("mapping", "resolution_m", m.resolution_m, 0.05, 2.0, "OctoMap cell edge, m"),
      num("mapping", "max_range_m", m.max_range_m, 1.0, 200.0, "sensor range R: longer rays only clear free space, m"),
      num("mapping", "min_range_m", m.min_range_m, 0.0, 5.0, "returns closer than this are the vehicle itself, m"),
      num("mapping", "prob_hit", m.prob_hit, 0.5, 1.0, "Bayes log-odds update of a hit (probability)"),
      num("mapping", "prob_miss", m.prob_miss, 0.0, 0.5, "... and of a miss"),
      num("mapping", "clamping_min", m.clamping_min, 0.0, 0.5, "occupancy clamping, lower (probability)"),
      num("mapping", "clamping_max", m.clamping_max, 0.5, 1.0, "occupancy clamping, upper (probability)"),
      num("mapping", "voxel_filter_size_m", m.voxel_filter_size_m, 0.0, 2.0, "PCL voxel-grid leaf before insertion, m (0: off)"),

      num("explorer", "cluster_size_m", e.cluster_size_m, 0.2, 20.0, "edge of the frontier clustering cube, m"),
      whole("explorer", "min_cluster_cells", e.min_cluster_cells, 1, 1e6, "smaller frontier clusters are not goals"),
      num("explorer", "max_direct_distance_m", e.max_direct_distance_m, 0.0, 1000.0, "D only within this range, m (0: the sensor range R, mapping.max_range_m)"),
      num("explorer", "view_point_max_shift_m", e.view_point_max_shift_m, 0.0, 5.0, "how far a view point may move off the walls, m"),
      whole("explorer", "unmark_after_changes", e.unmark_after_changes, 1, 1e6, "changed cells that make an inaccessible cluster eligible again"),
      num("explorer", "dead_end_confirm_s", pi.dead_end_confirm_s, 0.0, 60.0, "D empty this long before a re-position, s"),
      num("explorer", "goal_change_m", pi.goal_change_m, 0.0, 100.0, "a goal closer than this to the current one is the same goal, m"),
      num("explorer", "reposition_reached_m", pi.reposition_reached_m, 0.1, 20.0, "a re-position goal is reached this close, m"),
      num("explorer", "geofence_margin_m", pi.geofence_margin_m, 0.0, 100.0, "goals stay this far inside the plan's geofence, m"),
      num("explorer", "stall_s", pi.goal_progress.stall_s, 0.0, 600.0, "a goal not come closer to for this long is set aside, s (0: off)"),
      num("explorer", "stall_progress_m", pi.goal_progress.progress_m, 0.01, 100.0, "... closer by this much, m"),

      num("planner", "resolution_m", pl.cost.resolution_m, 0.05, 8.0, "D*+ cell edge: the map's cell times a power of two, m"),
      num("planner", "cost_unknown", pl.cost.cost_unknown, 1.0, kBig, "C_u: cost of an unknown cell (free is 1)"),
      num("planner", "cost_occupied", pl.cost.cost_occupied, 1.0, kBig, "C_o: cost of an occupied cell (>> C_u)"),
      whole("planner", "risk_radius_vox", pl.cost.risk_radius_vox, 0, 30, "r: risk term C_u/(d+1) within this many cells of a wall"),
      num("planner", "vehicle_radius_m", pl.cost.vehicle_radius_m, 0.0, 10.0, "clearance kept from walls (bounding sphere + margin), m"),
      num("planner", "snap_radius_m", pl.snap_radius_m, 0.0, 20.0, "start and goal move to a traversable cell within this, m"),
      whole("planner", "max_expansions", pl.max_expansions, 1, 1e9, "work bound of one search (goal set aside past it)"),
      whole("planner", "forward_budget", pl.forward_budget, 0, 1e9, "forward search from the vehicle in a repair (0: plain D* Lite)"),
      num("planner", "near_goal_fraction", pl.near_goal_fraction, 0.0, 1.0, "a change this near the goal makes a fresh search (0: always repair)"),

      num("apf", "influence_radius_m", a.influence_radius_m, 0.1, 30.0, "r_F: points farther away are ignored, m"),
      num("apf", "repulsive_gain", a.repulsive_gain, 0.0, 100.0, "L: per-point gain of F_r"),
      num("apf", "max_repulsive_m", a.max_repulsive_m, 0.0, 30.0, "saturation of |F_r|, m"),
      num("apf", "max_attractive_m", a.max_attractive_m, 0.0, 30.0, "saturation of |F_a|, m"),
      num("apf", "max_rate_m_s", a.max_rate_m_s, 0.0, 100.0, "saturation of |dF/dt|, m/s"),
      num("apf", "crop_m", t.stack.apf_crop_m, 0.1, 30.0, "scan points kept for the APF, around the sensor, m"),
      flag("apf", "hold_at_equilibrium", t.stack.apf_hold_at_equilibrium,
           "holds take F_r at p* = hold + F_r(p*), not at the vehicle (docs/control.md, Loop gain)"),
      flag("apf", "from_sensor", t.stack.apf_from_sensor, "rho from the lidar (the paper's), not the body origin"),

      list("nmpc", "state_weights", w.state, 0.0, kBig, "W_x on [p, v, roll, pitch] errors (8 numbers)"),
      num("nmpc", "terminal_factor", w.terminal_factor, 0.0, kBig, "W_x,N = factor * W_x"),
      list("nmpc", "input_weights", w.input, 0.0, kBig, "W_u on (u - u_ref), u = [thrust, roll_ref, pitch_ref]"),
      list("nmpc", "input_rate_weights", w.input_rate, 0.0, kBig, "W_du on (u_k - u_k-1)"),
      num("nmpc", "thrust_min_m_s2", b.thrust_min_m_s2, 0.0, 100.0, "mass-normalised thrust bounds, m/s^2"),
      num("nmpc", "thrust_max_m_s2", b.thrust_max_m_s2, 0.0, 100.0, ""),
      num("nmpc", "roll_max_rad", b.roll_max_rad, 0.01, 1.2, "attitude reference bounds, rad"),
      num("nmpc", "pitch_max_rad", b.pitch_max_rad, 0.01, 1.2, ""),
      num("nmpc", "droll_max_rad", b.droll_max_rad, 0.001, 1.2, "attitude reference change per prediction step, rad (Eq. 5)"),
      num("nmpc", "dpitch_max_rad", b.dpitch_max_rad, 0.001, 1.2, ""),

      num("safety", "scan_timeout_s", t.stack.scan_timeout_s, 0.05, 10.0, "no scan this long: scans lost (hold, then land)"),

      num("ground_link", "lost_after_s", t.ground_link.lost_after_s, 0.5, 3600.0,
          "no heartbeat echoing a status this recent, s of mission time: ground_link_lost"),
      flag("ground_link", "home_on_loss", t.ground_link.home_on_loss,
           "false: keep exploring when the link is lost; true: turn home home_after_s after the loss"),
      num("ground_link", "home_after_s", t.ground_link.home_after_s, 0.0, 36000.0,
          "... this long after the loss, s of mission time (unless the link returns first)"),
  };
}

int lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

double readNumber(const YAML::Node& n, const std::string& src, const std::string& field) {
  if (!n.IsScalar()) throw TuningError(src, lineOf(n), field, "expected a number");
  const std::string& s = n.Scalar();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    throw TuningError(src, lineOf(n), field, "expected a number, got '" + s + "'");
  if (!std::isfinite(v)) throw TuningError(src, lineOf(n), field, "must be finite, got '" + s + "'");
  return v;
}

std::string fmt(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string range(const Field& f) { return "[" + fmt(f.lo) + ", " + fmt(f.hi) + "]"; }

void applyField(const Field& f, const YAML::Node& n, const std::string& src) {
  const std::string name = f.section + "." + f.key;
  if (f.flag) {
    if (!n.IsScalar() || (n.Scalar() != "true" && n.Scalar() != "false"))
      throw TuningError(src, lineOf(n), name, "expected true or false" + (n.IsScalar() ? ", got '" + n.Scalar() + "'" : std::string()));
    *f.flag = n.Scalar() == "true";
    return;
  }
  if (f.integer) {
    const double v = readNumber(n, src, name);
    if (v != std::floor(v)) throw TuningError(src, lineOf(n), name, "expected a whole number, got '" + n.Scalar() + "'");
    if (v < f.lo || v > f.hi) throw TuningError(src, lineOf(n), name, n.Scalar() + " is outside " + range(f));
    f.set_int(static_cast<long long>(v));
    return;
  }
  if (f.doubles.size() == 1) {
    const double v = readNumber(n, src, name);
    if (v < f.lo || v > f.hi) throw TuningError(src, lineOf(n), name, n.Scalar() + " is outside " + range(f));
    *f.doubles[0] = v;
    return;
  }
  if (!n.IsSequence() || n.size() != f.doubles.size())
    throw TuningError(src, lineOf(n), name, "expected a list of " + std::to_string(f.doubles.size()) + " numbers");
  std::vector<double> vals;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = name + "[" + std::to_string(i) + "]";
    const double v = readNumber(n[i], src, item);
    if (v < f.lo || v > f.hi) throw TuningError(src, lineOf(n[i]), item, n[i].Scalar() + " is outside " + range(f));
    vals.push_back(v);
  }
  for (std::size_t i = 0; i < vals.size(); ++i) *f.doubles[i] = vals[i];
}

// What the libraries check, and what only the combination knows.
void validateCombination(const FlightTuning& t, const std::string& src, const std::map<std::string, int>& lines) {
  const auto line = [&](const std::string& f) {
    const auto it = lines.find(f);
    return it == lines.end() ? 0 : it->second;
  };
  const auto check = [&](const std::string& section, const std::function<void()>& fn) {
    try {
      fn();
    } catch (const std::exception& ex) {
      throw TuningError(src, line(section), section, ex.what());
    }
  };
  check("mapping", [&] { t.pipeline.mapper.validate(); });
  check("explorer", [&] { t.pipeline.explorer.validate(); });
  check("planner", [&] { t.pipeline.planner.cost.validate(); });
  check("nmpc", [&] { control::validate(t.stack.controller.nmpc); });
  check("ground_link", [&] { t.ground_link.validate(); });
  // The cost layer reads the map at a coarser depth of the same octree.
  const double ratio = t.pipeline.planner.cost.resolution_m / t.pipeline.mapper.resolution_m;
  const double k = std::round(std::log2(ratio));
  if (!(ratio >= 1.0 - 1e-9) || std::fabs(ratio - std::exp2(k)) > 1e-6 * ratio)
    throw TuningError(src, line("planner.resolution_m"), "planner.resolution_m",
                      fmt(t.pipeline.planner.cost.resolution_m) + " is not mapping.resolution_m (" +
                          fmt(t.pipeline.mapper.resolution_m) + ") times a power of two");
  if (t.stack.controller.nmpc.bounds.thrust_min_m_s2 >= t.stack.controller.nmpc.bounds.thrust_max_m_s2)
    throw TuningError(src, line("nmpc.thrust_min_m_s2"), "nmpc.thrust_min_m_s2", "must be below nmpc.thrust_max_m_s2");
}

}  // namespace

void applyFlightTuningYaml(const std::string& text, const std::string& source, FlightTuning& tuning) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& ex) {
    throw TuningError(source, ex.mark.line >= 0 ? ex.mark.line + 1 : 0, "yaml", ex.msg);
  }
  if (root.IsNull()) return;  // an empty file changes nothing
  if (!root.IsMap()) throw TuningError(source, lineOf(root), "<root>", "expected a mapping of sections");

  FlightTuning work = tuning;
  const std::vector<Field> table = fields(work);
  std::set<std::string> sections;
  for (const auto& f : table) sections.insert(f.section);
  std::map<std::string, int> lines;
  std::set<std::string> seen_sections;
  for (const auto& skv : root) {
    const std::string section = skv.first.as<std::string>();
    if (!sections.count(section)) {
      std::string known;
      for (const auto& s : sections) known += (known.empty() ? "" : ", ") + s;
      throw TuningError(source, lineOf(skv.first), section, "unknown section (known: " + known + ")");
    }
    if (!seen_sections.insert(section).second) throw TuningError(source, lineOf(skv.first), section, "given twice");
    lines[section] = lineOf(skv.first);
    if (skv.second.IsNull()) continue;
    if (!skv.second.IsMap()) throw TuningError(source, lineOf(skv.second), section, "expected a mapping of keys");
    std::set<std::string> seen;
    for (const auto& kv : skv.second) {
      const std::string key = kv.first.as<std::string>();
      const std::string name = section + "." + key;
      const Field* f = nullptr;
      for (const auto& c : table)
        if (c.section == section && c.key == key) f = &c;
      if (!f) throw TuningError(source, lineOf(kv.first), name, "unknown key (typo?)");
      if (!seen.insert(key).second) throw TuningError(source, lineOf(kv.first), name, "given twice");
      lines[name] = lineOf(kv.first);
      applyField(*f, kv.second, source);
    }
  }
  validateCombination(work, source, lines);
  tuning = work;
}

void validateFlightTuning(const FlightTuning& tuning, const std::string& source) {
  validateCombination(tuning, source, {});
}

void applyFlightTuningFile(const std::string& path, FlightTuning& tuning) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TuningError(path, 0, "file", "cannot open the tuning file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (1u << 20)) throw TuningError(path, 0, "file", "larger than 1 MiB: not a tuning file");
  applyFlightTuningYaml(ss.str(), path, tuning);
}

std::string flightTuningYaml(const FlightTuning& tuning) {
  FlightTuning copy = tuning;
  std::ostringstream out;
  std::string section;
  for (const auto& f : fields(copy)) {
    if (f.section != section) {
      section = f.section;
      out << section << ":\n";
    }
    std::string value;
    if (f.flag) {
      value = *f.flag ? "true" : "false";
    } else if (f.integer) {
      value = fmt(f.get_int());
    } else if (f.doubles.size() == 1) {
      value = fmt(*f.doubles[0]);
    } else {
      value = "[";
      for (std::size_t i = 0; i < f.doubles.size(); ++i) value += (i ? ", " : "") + fmt(*f.doubles[i]);
      value += "]";
    }
    out << "  " << f.key << ": " << value;
    if (!f.doc.empty()) out << "  # " << f.doc;
    out << "\n";
  }
  return out.str();
}

}  // namespace mcq::flight
