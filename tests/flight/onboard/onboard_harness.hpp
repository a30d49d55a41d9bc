#pragma once
// The onboard layer on a bench: no DDS participant, no simulator, no clock.
// Each 5 ms step hands it an IMU sample (level, at rest: the accelerometer
// reads gravity), a navigation fix where the test puts the vehicle and, every
// 100 ms, a scan of a straight 5 m tube around it; the outputs (rotor
// commands, status, events) are recorded in order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "app/flight_tuning.hpp"
#include "onboard/onboard.hpp"
#include "../mapping/synthetic_tube_scan.hpp"

namespace mcq::testing {

struct RecordedOutputs final : onboard::OnboardOutputs {
  struct Command {
    std::uint64_t step;
    double t_s;
    onboard::Rotors omega;
  };
  std::vector<Command> commands;
  std::vector<autonomy::FlightStatus> statuses;
  std::vector<onboard::OnboardEvent> events;
  void rotors(std::uint64_t step, double t_s, const onboard::Rotors& omega) override {
    commands.push_back({step, t_s, omega});
  }
  void status(const autonomy::FlightStatus& s) override { statuses.push_back(s); }
  void event(const onboard::OnboardEvent& e) override { events.push_back(e); }
  std::size_t count(const std::string& code) const {
    return static_cast<std::size_t>(
        std::count_if(events.begin(), events.end(), [&](const auto& e) { return e.code == code; }));
  }
  const onboard::OnboardEvent* find(const std::string& code) const {
    for (const auto& e : events)
      if (e.code == code) return &e;
    return nullptr;
  }
};

// A scan of the tube from p_W (identity attitude, lidar at the body origin).
inline onboard::LidarScanSample tubeScanAt(double t_s, const Eigen::Vector3d& p_W) {
  mapping::testing::TubeScanConfig c;
  c.azimuth_steps = 360;  // a coarse sweep keeps the tests quick
  const auto pts = mapping::testing::tubeScan(p_W, c);
  onboard::LidarScanSample s;
  s.t_s = t_s;
  s.max_range_m = 30.f;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3f l = pts[i] - p_W.cast<float>();
    s.points_L.push_back({l.x(), l.y(), l.z(), static_cast<std::uint16_t>(i / 360)});
  }
  return s;
}

class OnboardBench {
 public:
  explicit OnboardBench(onboard::JobRunner& runner, onboard::OnboardConfig config = {})
      : tuning_(flight::defaultFlightTuning()),
        onboard_(config, tuning_.stack, tuning_.pipeline, runner, out) {}

  // One control step at t: IMU and fix (when on), a scan every 100 ms (when on).
  onboard::Rotors step(double t) {
    const std::uint64_t n = static_cast<std::uint64_t>(std::llround(t / 0.005));
    if (scans && n % 20 == 0) onboard_.onScan(tubeScanAt(t, p_W));
    if (fixes) onboard_.onFix({t, p_W, Eigen::Vector3d::Zero()}, t);
    if (!imu) return onboard_.stepWithoutImu(t, {n, static_cast<long long>(n) * 5000000, t, true});
    control::ImuReading r;
    r.t_s = t;
    r.f_B = Eigen::Vector3d(0, 0, tuning_.stack.controller.vehicle.gravity_m_s2);
    onboard_.onImu(r, t);
    return onboard_.step({n, static_cast<long long>(n) * 5000000, t, true});
  }
  // Steps every 5 ms in [t0, t1).
  void fly(double t0, double t1) {
    for (long n = std::lround(t0 / 0.005); n < std::lround(t1 / 0.005); ++n) step(0.005 * static_cast<double>(n));
  }
  // A plan accepted, the start given at t = 0.1 s, at take-off height by 1 s:
  // exploring.
  void takeOff() {
    mission::MissionPlan plan;
    plan.plan_id = "bench";
    plan.time_budget_s = 600.0;
    ASSERT_TRUE(onboard_.offerPlan(plan, 0.0).accepted);
    fly(0.0, 0.1);
    ASSERT_TRUE(onboard_.command(mission::CommandKind::Start, "test", 0.1).accepted);
    fly(0.1, 0.5);
    ASSERT_EQ(onboard_.phase(), mission::Phase::TakeOff);
    p_W.z() += plan.takeoff_height_m;
    fly(0.5, 1.0);
    ASSERT_EQ(onboard_.phase(), mission::Phase::Explore);
  }
  double hover_rad_s() const {
    const auto& v = tuning_.stack.controller.vehicle;
    return std::sqrt(v.mass_kg * v.gravity_m_s2 / (8.0 * v.thrust_coeff_N_s2));
  }

  RecordedOutputs out;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  bool imu = true, fixes = true, scans = true;
  onboard::Onboard& onboard() { return onboard_; }

 private:
  flight::FlightTuning tuning_;
  onboard::Onboard onboard_;
};

}  // namespace mcq::testing
