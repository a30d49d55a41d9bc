// VehicleParams::fromYaml: overrides on top of the baseline, strict about
// names and types so that a typo in a file never silently flies the baseline.
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "dynamics/vehicle_params.hpp"

namespace mcq::dynamics {
namespace {

std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

double readScalar(const YAML::Node& n, const std::string& field) {
  if (!n.IsScalar()) throw ParamsError(field, "expected a number");
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw ParamsError(field, "expected a number, got '" + n.Scalar() + "'");
  }
}

Eigen::Vector3d readVector3(const YAML::Node& n, const std::string& field) {
  if (!n.IsSequence() || n.size() != 3) throw ParamsError(field, "expected a list of 3 numbers");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    v[static_cast<Eigen::Index>(i)] = readScalar(n[i], field + "[" + std::to_string(i) + "]");
  }
  return v;
}

// Either 3 numbers (principal moments, diagonal) or 9 numbers (row-major).
Eigen::Matrix3d readInertia(const YAML::Node& n, const std::string& field) {
  if (n.IsSequence() && n.size() == 3) return readVector3(n, field).asDiagonal();
  if (!n.IsSequence() || n.size() != 9) {
    throw ParamsError(field, "expected 3 (diagonal) or 9 (row-major) numbers");
  }
  Eigen::Matrix3d J;
  for (std::size_t i = 0; i < 9; ++i) {
    J(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) =
        readScalar(n[i], field + "[" + std::to_string(i) + "]");
  }
  return J;
}

using Setter = std::function<void(const YAML::Node&, const std::string&)>;

int lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// Where each field was read (1-based line), so that a value refused later by
// validate() is reported at its line too.
using FieldLines = std::map<std::string, int>;

// Applies every key of `map` via its setter; unknown keys are errors. Every
// error carries the file and the line of the offending key or value.
void applyMap(const YAML::Node& map, const std::string& prefix,
              const std::map<std::string, Setter>& setters, const std::string& file, FieldLines& lines) {
  if (!map.IsMap())
    throw ParamsError(prefix.empty() ? "<root>" : prefix, "expected a mapping", file, lineOf(map));
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    const std::string field = joinKey(prefix, key);
    const auto it = setters.find(key);
    if (it == setters.end()) throw ParamsError(field, "unknown field (typo?)", file, lineOf(kv.first));
    if (lines.count(field) != 0) throw ParamsError(field, "given twice", file, lineOf(kv.first));
    lines[field] = lineOf(kv.first);
    try {
      it->second(kv.second, field);
    } catch (const ParamsError& e) {
      if (e.line() > 0) throw;
      throw ParamsError(e.field(), e.reason(), file, lineOf(kv.second));
    }
  }
}

Setter scalar(double& target) {
  return [&target](const YAML::Node& n, const std::string& f) { target = readScalar(n, f); };
}

}  // namespace

VehicleParams VehicleParams::fromYaml(const std::string& path) {
  {
    std::ifstream probe(path);
    if (!probe) throw ParamsError("<file>", "cannot open vehicle params file '" + path + "'");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParamsError("<file>", "cannot parse: " + e.msg, path, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
  FieldLines lines;
  VehicleParams p = marsBaseline();
  if (root.IsNull()) {
    p.validate();
    return p;
  }

  const std::map<std::string, Setter> atmosphere{
      {"rho_kg_m3", scalar(p.atmosphere.rho_kg_m3)}, {"g_m_s2", scalar(p.atmosphere.g_m_s2)},
      {"p_Pa", scalar(p.atmosphere.p_Pa)},           {"T_K", scalar(p.atmosphere.T_K)},
      {"R_J_kgK", scalar(p.atmosphere.R_J_kgK)},     {"mu_Pa_s", scalar(p.atmosphere.mu_Pa_s)},
      {"gamma", scalar(p.atmosphere.gamma)}};
  const std::map<std::string, Setter> motor{
      {"torque_constant_Nm_A", scalar(p.motor.torque_constant_Nm_A)},
      {"resistance_ohm", scalar(p.motor.resistance_ohm)},
      {"esc_efficiency", scalar(p.motor.esc_efficiency)}};
  const std::map<std::string, Setter> battery{
      {"capacity_Wh", scalar(p.battery.capacity_Wh)},
      {"avionics_power_W", scalar(p.battery.avionics_power_W)}};

  const std::map<std::string, Setter> top{
      {"mass_kg", scalar(p.mass_kg)},
      {"inertia_kg_m2",
       [&p](const YAML::Node& n, const std::string& f) { p.inertia_kg_m2 = readInertia(n, f); }},
      {"arm_m", scalar(p.arm_m)},
      {"rotor_radius_m", scalar(p.rotor_radius_m)},
      {"K_T_N_s2", scalar(p.K_T_N_s2)},
      {"K_D_Nm_s2", scalar(p.K_D_Nm_s2)},
      {"coefficients_rho_kg_m3", scalar(p.coefficients_rho_kg_m3)},
      {"rotor_inertia_kg_m2", scalar(p.rotor_inertia_kg_m2)},
      {"motor_tau_s", scalar(p.motor_tau_s)},
      {"omega_min_rad_s", scalar(p.omega_min_rad_s)},
      {"omega_max_rad_s", scalar(p.omega_max_rad_s)},
      {"linear_drag_N_s_m",
       [&p](const YAML::Node& n, const std::string& f) {
         p.linear_drag_N_s_m =
             n.IsScalar() ? Eigen::Vector3d::Constant(readScalar(n, f)) : readVector3(n, f);
       }},
      {"bounding_radius_m", scalar(p.bounding_radius_m)},
      {"p_B_lidar_m",
       [&p](const YAML::Node& n, const std::string& f) { p.p_B_lidar_m = readVector3(n, f); }},
      {"atmosphere",
       [&](const YAML::Node& n, const std::string& f) { applyMap(n, f, atmosphere, path, lines); }},
      {"motor", [&](const YAML::Node& n, const std::string& f) { applyMap(n, f, motor, path, lines); }},
      {"battery", [&](const YAML::Node& n, const std::string& f) { applyMap(n, f, battery, path, lines); }},
  };
  applyMap(root, "", top, path, lines);
  try {
    p.validate();
  } catch (const ParamsError& e) {
    // A value refused as a whole is reported at the line it was given on
    // (nothing: the baseline's own value broke a rule together with another).
    const auto it = lines.find(e.field());
    throw ParamsError(e.field(), e.reason(), path, it == lines.end() ? 0 : it->second);
  }
  return p;
}

}  // namespace mcq::dynamics
