#pragma once
// Every conversion between the simulator's plain C++ types and DDS messages,
// in one place.

#include <cmath>
#include <string>
#include <vector>

#include "mcq_lidar.h"
#include "mcq_sim.h"
#include "mcq_vehicle.h"
#include "dds/conversions.hpp"

#include "engine/simulation.hpp"

namespace mcq::sim {

using dds::quatToMsg;
using dds::stampNs;
using dds::vec3ToMsg;

inline void fillState(const Simulation& sim, msg::VehicleState& m) {
  const auto& e = sim.estimate();
  m.stamp(stampNs(sim.time_ns()));
  m.step(sim.step());
  m.p_W(vec3ToMsg(e.p_W));
  m.v_W(vec3ToMsg(e.v_W));
  m.q_WB(quatToMsg(e.q_WB));
  m.w_B(vec3ToMsg(e.w_B));
  m.valid(true);
}

inline void fillImu(const Simulation& sim, msg::ImuSample& m) {
  const auto& s = sim.imu();
  m.stamp(stampNs(sim.time_ns()));
  m.step(sim.step());
  m.q_WB(quatToMsg(s.q_WB));
  m.w_B(vec3ToMsg(s.w_B));
  m.f_B(vec3ToMsg(s.f_B));
  m.valid(true);
}

// Points in the lidar frame; the time offset in units of 10 us (see idl).
inline void fillScan(const Simulation& sim, msg::LidarScan& m) {
  const auto& pts = sim.scan();
  m.stamp(stampNs(sim.time_ns()));
  m.seq(sim.scanSeq());
  m.p_B_L(vec3ToMsg(sim.config().vehicle.vehicle.p_B_lidar_m));
  m.max_range_m(static_cast<float>(sim.config().lidar.max_range_m));
  m.rings(static_cast<uint16_t>(sim.config().lidar.rings));
  auto& out = m.points();
  out.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    out[i].x(pts[i].x);
    out[i].y(pts[i].y);
    out[i].z(pts[i].z);
    out[i].ring(pts[i].ring);
    const double units = std::round(static_cast<double>(pts[i].t_offset_s) * 1e5);
    out[i].t_offset_10us(static_cast<uint16_t>(units < 0 ? 0 : (units > 65535 ? 65535 : units)));
  }
}

inline void fillBattery(const Simulation& sim, msg::BatteryState& m) {
  const auto& e = sim.energy();
  m.stamp(stampNs(sim.time_ns()));
  m.soc(e.soc);
  m.energy_used_J(e.energy_used_J);
  m.capacity_J(e.battery_capacity_J);
  m.power_W(e.total_power_W);
  for (int i = 0; i < 8; ++i) m.rotor_power_W()[i] = e.rotor_power_W[i];
}

inline void fillEvent(const SimEvent& ev, std::int64_t t_ns, std::uint32_t seq, msg::Event& m) {
  m.stamp(stampNs(t_ns));
  m.seq(seq);
  m.source("sim");
  m.severity(ev.error ? msg::SEVERITY_ERROR : msg::SEVERITY_INFO);
  m.code(ev.code);
  m.text(ev.text);
}

}  // namespace mcq::sim
