// Safety on bad data over real DDS: while mcq_flight flies mcq_sim
// in lockstep, a third participant (this test) publishes NaN, inf, absurd and
// out-of-order VehicleState, LidarScan and SimClock samples onto the mission's
// domain. The flight must keep flying as if nothing happened, count every one
// in MissionStatus.rejected_samples and name each kind in its events. Then a
// loss: the simulator's lidar dies (mcq_sim --faults, lidar_dropout),
// and the flight must hold position, then land in place, never crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dds/node.hpp"
#include "flight_log_reader.hpp"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"
#include "mission/command.hpp"
#include "mission_harness.hpp"

namespace {

namespace msg = mcq::msg;
namespace topics = mcq::dds::topics;
using mcq::testing::MissionRunOptions;
using mcq::testing::MissionRunResult;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long long kDtNs = 5000000;  // mcq_sim's default 200 Hz step

msg::Vec3 vec(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

msg::Stamp stampNs(long long t) {
  msg::Stamp s;
  s.t_ns(t);
  return s;
}

// A plausible hovering state at step `step`, to be spoilt one field at a time.
msg::VehicleState state(unsigned long long step) {
  msg::VehicleState m;
  m.stamp(stampNs(static_cast<long long>(step) * kDtNs));
  m.step(step);
  m.p_W(vec(5, 0, -1.2));
  m.v_W(vec(0, 0, 0));
  msg::Quat q;
  q.w(1);
  q.x(0);
  q.y(0);
  q.z(0);
  m.q_WB(q);
  m.w_B(vec(0, 0, 0));
  m.valid(true);
  return m;
}

msg::LidarScan scan(long long t_ns, std::uint32_t seq, float value) {
  msg::LidarScan m;
  m.stamp(stampNs(t_ns));
  m.seq(seq);
  m.p_B_L(vec(0, 0, 0.1));
  m.max_range_m(30.f);
  m.rings(16);
  m.points().resize(1000);
  for (std::size_t i = 0; i < m.points().size(); ++i) {
    auto& p = m.points()[i];
    p.x(value);  // a wall 1 m ahead: dangerous if it were believed
    p.y(static_cast<float>(i % 40) * 0.05f - 1.0f);
    p.z(static_cast<float>(i / 40) * 0.05f - 0.6f);
    p.ring(static_cast<std::uint16_t>(i % 16));
  }
  return m;
}

msg::SimClock clockAt(unsigned long long step, std::uint32_t scan_seq) {
  msg::SimClock c;
  c.step(step);
  c.stamp(stampNs(static_cast<long long>(step) * kDtNs));
  c.dt_ns(kDtNs);
  c.lockstep(true);
  c.scan_seq(scan_seq);
  c.battery_t_ns(-1);
  c.running(true);
  return c;
}

// The third participant: waits for its writers to match the flight stack's
// readers, follows the clock, and writes every bad sample once.
class Injector {
 public:
  explicit Injector(int domain)
      : node_("test_injector", domain, mcq::dds::topology::Process::Sim),
        clock_w_(node_.writer(topics::kClock)),
        state_w_(node_.writer(topics::kVehicleState)),
        scan_w_(node_.writer(topics::kLidarLockstep)),
        clock_r_(node_.reader(topics::kClock)) {}

  // Writes the next bad sample once the writers have matched the flight
  // stack's readers, stamped from the newest clock seen; at most one every
  // two simulator steps. The flight's readers keep the last 8 states and 2
  // scans: a burst would push out the real sample of the step the flight
  // waits for and stall the lockstep (a flood is not what this test is
  // about, see docs/interfaces.md). Returns how many are written.
  int injectNext() {
    // The simulator's clock; this participant's own bad clocks come back to
    // it too and are left out the same way the flight stack leaves them out.
    msg::SimClock c;
    while (clock_r_.take(c)) {
      const bool consistent = c.running() && c.lockstep() && c.dt_ns() == kDtNs &&
                              c.stamp().t_ns() == static_cast<long long>(c.step()) * kDtNs;
      if (consistent && (!last_ || (c.step() >= last_->step() && c.step() <= last_->step() + 1000))) last_ = c;
    }
    if (!last_ || clock_w_.matched() < 1 || state_w_.matched() < 1 || scan_w_.matched() < 1) return written_;
    if (written_ >= kCount || (written_ > 0 && last_->step() < last_step_ + 2)) return written_;
    last_step_ = last_->step();
    write(written_, last_->step(), last_->stamp().t_ns(), last_->scan_seq());
    return ++written_;
  }
  static constexpr int kCount = 20;

 private:
  // Sample i of the list, for the clock at step k (time t, scan seq).
  void write(int i, unsigned long long k, long long t, std::uint32_t seq) {
    constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
    const long long ahead = 400000000;  // 0.4 s: fresh even if this test sees the clock late
    msg::VehicleState s = state(k + 1);
    msg::LidarScan sc;
    msg::SimClock ck = clockAt(k, seq);
    switch (i) {
      case 0: s.p_W(vec(kNaN, 0, -1.2)); break;          // non-finite position
      case 1: s.v_W(vec(kInf, 0, 0)); break;             // infinite velocity
      case 2: s.p_W(vec(1e6, 0, 0)); break;              // position beyond 100 km
      case 3: s.v_W(vec(500, 0, 0)); break;              // speed above 50 m/s
      case 4: s.q_WB().w(2.0); break;                    // attitude quaternion not unit
      case 5: s = state(200); break;                     // stamp 1 s: goes backwards
      case 6: s = state(1000000); break;                 // 5000 s: ahead of the clock
      case 7:                                            // stamp does not match its step
        s = state(k + 2000);
        s.stamp(stampNs(static_cast<long long>(k + 2000) * kDtNs + 12345));
        break;
      case 8: sc = scan(t + ahead, seq + 1000, kNaNf); break;       // NaN points
      case 9:                                                         // infinite max range
        sc = scan(t + ahead, seq + 1000, 1.0f);
        sc.max_range_m(std::numeric_limits<float>::infinity());
        break;
      case 10: sc = scan(t - 3000000000LL, seq + 1000, 1.0f); break;   // 3 s old: stale
      case 11: sc = scan(t + 100000000000LL, seq + 1000, 1.0f); break; // 100 s in the future
      case 12: sc = scan(t + ahead, seq + 1000, 1.0f); break;          // sequence far ahead
      case 13: sc = scan(t + ahead, 1, 1.0f); break;                   // sequence goes backwards
      case 14: ck.dt_ns(0); break;                                      // step length 0
      case 15: ck.stamp(stampNs(t + 1000000000LL)); break;              // stamp != step x dt
      case 16: ck.lockstep(false); break;                               // the other mode
      case 17: ck = clockAt(k + 1000000, seq); break;                   // 5000 s ahead
      case 18: ck = clockAt(1, seq); break;                             // goes backwards
      case 19:                                                          // a far-ahead "stopped"
        ck = clockAt(k + 2000000, seq);
        ck.running(false);
        break;
      default: return;
    }
    if (i < 8) state_w_.write(s);
    else if (i < 14) scan_w_.write(sc);
    else clock_w_.write(ck);
  }

  int written_ = 0;
  unsigned long long last_step_ = 0;
  mcq::dds::Node node_;
  mcq::dds::Writer<msg::SimClock> clock_w_;
  mcq::dds::Writer<msg::VehicleState> state_w_;
  mcq::dds::Writer<msg::LidarScan> scan_w_;
  mcq::dds::Reader<msg::SimClock> clock_r_;
  std::optional<msg::SimClock> last_;
};

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool has(const std::vector<std::string>& v, const char* x) { return std::find(v.begin(), v.end(), x) != v.end(); }

TEST(BadSamplesOverDds, RejectedCountedNamedAndTheFlightFliesOn) {
  MissionRunOptions o;
  o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml";
  o.plan.plan_id = "bad-samples";
  o.plan.time_budget_s = 30.0;
  o.sim_duration_s = 200.0;
  o.wall_limit = std::chrono::seconds(400);
  o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/bad-samples";
  std::filesystem::remove_all(o.run_dir);

  std::unique_ptr<Injector> injector;
  int injected = 0;
  std::uint32_t rejected_before = 0;
  double injected_at_s = -1.0;
  const auto r = mcq::testing::runMission(o, [&](int domain, const MissionRunResult& so_far) {
    if (injected >= Injector::kCount || so_far.status.empty()) return;
    const auto& last = so_far.status.back();
    if (!injector) {
      // In the middle of the exploration, well after take-off.
      if (static_cast<mcq::mission::Phase>(last.phase) != mcq::mission::Phase::Explore || last.t_s < 10.0) return;
      injector = std::make_unique<Injector>(domain);
      rejected_before = last.rejected_samples;
      injected_at_s = last.t_s;
    }
    injected = injector->injectNext();
  });
  ASSERT_TRUE(r.start_accepted) << r.start_reason;
  ASSERT_EQ(injected, Injector::kCount) << "the injector did not match the flight stack in time";
  // The flight flew on: the whole mission, no failsafe, no collision, back home.
  EXPECT_TRUE(r.landed) << ::testing::PrintToString(r.phases);
  EXPECT_FALSE(has(r.phases, "failsafe")) << ::testing::PrintToString(r.phases);
  EXPECT_EQ(r.collisions(), 0u);
  for (const char* ph : {"takeoff", "explore", "homing", "landing", "landed"}) EXPECT_TRUE(has(r.phases, ph)) << ph;
  double max_dist = 0.0;
  for (const auto& s : r.status) max_dist = std::max(max_dist, s.distance_from_base_m);
  EXPECT_GT(max_dist, 5.0);
  EXPECT_LT(r.status.back().distance_from_base_m, 1.5);
  EXPECT_EQ(r.flight_exit, 0);
  // Counted in the telemetry: every injected sample.
  EXPECT_GE(r.status.back().rejected_samples, rejected_before + static_cast<std::uint32_t>(injected))
      << "before " << rejected_before << " at t = " << injected_at_s << " s";
  // Named in the events (the flight's own record, events.csv): each kind.
  const std::string events = readText(o.run_dir + "/flight/events.csv");
  for (const char* why :
       {"vehicle state: non-finite position, velocity or rate", "vehicle state: position beyond 100 km",
        "vehicle state: speed above 50 m/s", "vehicle state: attitude quaternion not unit",
        "vehicle state: stamp goes backwards", "s ahead of the simulator clock",
        "vehicle state: stamp does not match its step", "lidar scan: 1000 of 1000 points non-finite or out of range",
        "lidar scan: max range not finite", "lidar scan: stale:", "ahead of the clock's",
        "lidar scan: sequence number goes backwards", "simulator clock: step length 0 ns",
        "simulator clock: stamp does not match step", "simulator clock: clock switches to real time during the run",
        "simulator clock: step jumps", "simulator clock: step goes backwards"})
    EXPECT_NE(events.find(why), std::string::npos) << "no event names: " << why;
  // ... and sent over DDS as events.
  EXPECT_GE(std::count(r.flight_event_codes.begin(), r.flight_event_codes.end(), "sample_rejected"), 20);

  // Flew as if nothing had happened: lockstep makes a run a function of its
  // seed, so the same mission without the injector must give the same record,
  // row for row, every column but the rejected count.
  o.run_dir += "-clean";
  std::filesystem::remove_all(o.run_dir);
  const auto clean = mcq::testing::runMission(o);
  ASSERT_TRUE(clean.landed) << ::testing::PrintToString(clean.phases);
  const auto a = mcq::testing::readFlightLog(std::string(MCQ_BINARY_DIR) + "/test-runs/bad-samples/flight/flight_log.csv");
  const auto b = mcq::testing::readFlightLog(o.run_dir + "/flight/flight_log.csv");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 300u);
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    for (const auto& [name, col] : a.column) {
      if (name == "rejected_samples") continue;
      ASSERT_EQ(a.rows[i][col], b.rows[i].at(b.column.at(name))) << "row " << i << " column " << name;
    }
}

TEST(BadSamplesOverDds, ScansLostHoldThenLandInPlace) {
  MissionRunOptions o;
  o.world = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/straight.yaml";
  o.plan.plan_id = "scan-loss";
  o.plan.time_budget_s = 120.0;
  o.sim_duration_s = 200.0;
  o.wall_limit = std::chrono::seconds(400);
  o.run_dir = std::string(MCQ_BINARY_DIR) + "/test-runs/scan-loss";
  std::filesystem::remove_all(o.run_dir);
  std::filesystem::create_directories(o.run_dir);
  {  // The lidar dies for good at 20 s (mcq_sim --faults, idl/dictionary/faults).
    std::ofstream f(o.run_dir + "/faults.yaml");
    f << "faults:\n  - {kind: lidar_dropout, at_s: 20}\n";
  }
  o.sim_args = {"--faults", o.run_dir + "/faults.yaml"};
  const auto r = mcq::testing::runMission(o);
  ASSERT_TRUE(r.start_accepted) << r.start_reason;
  EXPECT_TRUE(r.landed) << ::testing::PrintToString(r.phases);
  EXPECT_EQ(r.collisions(), 0u);
  EXPECT_EQ(r.flight_exit, 0);
  // explore -> failsafe (hold) -> landing -> landed, and never homing: it
  // cannot know the way without scans.
  const auto at = [&](const char* ph) { return std::find(r.phases.begin(), r.phases.end(), ph); };
  ASSERT_NE(at("failsafe"), r.phases.end()) << ::testing::PrintToString(r.phases);
  ASSERT_NE(at("landing"), r.phases.end());
  EXPECT_LT(at("explore"), at("failsafe"));
  EXPECT_LT(at("failsafe"), at("landing"));
  EXPECT_LT(at("landing"), at("landed"));
  EXPECT_EQ(at("homing"), r.phases.end());

  // From the flight's record: when, for how long, and where. The vehicle
  // was flying at up to 0.8 m/s when the scans stopped: it brakes to the
  // point where the failsafe found it and holds there.
  const auto log = mcq::testing::readFlightLog(o.run_dir + "/flight/flight_log.csv");
  double fs_t0 = -1, fs_t1 = -1, landing_t0 = -1;
  std::vector<Eigen::Vector3d> held;
  Eigen::Vector3d fs_p0 = Eigen::Vector3d::Zero(), land_p = Eigen::Vector3d::Zero();
  double excursion = 0.0, held_speed = 0.0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const std::string& ph = log.text(i, "phase");
    const Eigen::Vector3d p(log.num(i, "x_m"), log.num(i, "y_m"), log.num(i, "z_m"));
    const Eigen::Vector3d v(log.num(i, "vx_m_s"), log.num(i, "vy_m_s"), log.num(i, "vz_m_s"));
    const double t = log.num(i, "t_s");
    if (ph == "failsafe") {
      if (fs_t0 < 0) {
        fs_t0 = t;
        fs_p0 = p;
      }
      fs_t1 = t;
      excursion = std::max(excursion, (p - fs_p0).norm());
      if (t >= fs_t0 + 4.0) {  // braked: it holds
        held.push_back(p);
        held_speed = std::max(held_speed, v.norm());
      }
    }
    if (ph == "landing" && landing_t0 < 0) landing_t0 = t;
    if (ph == "landing" || ph == "landed") land_p = p;
  }
  ASSERT_GT(held.size(), 40u);
  Eigen::Vector3d hold_p = Eigen::Vector3d::Zero();
  for (const auto& p : held) hold_p += p / static_cast<double>(held.size());
  double spread = 0.0;
  for (const auto& p : held) spread = std::max(spread, (p - hold_p).norm());
  std::printf("scans stop at 20.0 s: failsafe %.2f..%.2f s, excursion %.3f m from the entry point, "
              "then held within %.3f m at <= %.3f m/s; landing from %.2f s, landed %.3f m (horizontal) "
              "from the hold point\n",
              fs_t0, fs_t1, excursion, spread, held_speed, landing_t0, (land_p - hold_p).head<2>().norm());
  // Failsafe after the scan timeout (0.6 s) plus the confirmation (0.5 s).
  EXPECT_GT(fs_t0, 20.0);
  EXPECT_LT(fs_t0, 21.5);
  EXPECT_LT(excursion, 1.0);   // braking from 0.8 m/s at 0.6 m/s^2 is 0.53 m
  EXPECT_LT(spread, 0.15);     // it held its position (2 cm estimate noise per axis)
  EXPECT_LT(held_speed, 0.15);
  EXPECT_NEAR(landing_t0 - fs_t0, 10.0, 0.3);              // failsafe_land_after_s
  EXPECT_LT((land_p - hold_p).head<2>().norm(), 0.3);       // landed in place
  const std::string events = readText(o.run_dir + "/flight/events.csv");
  EXPECT_NE(events.find("failsafe: lidar scans lost, holding position"), std::string::npos);
  EXPECT_NE(events.find("landing in place"), std::string::npos);
}

}  // namespace
