#include "app/viewer.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <thread>
#include <vector>

#include "mcq_lidarPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"
#include "mcq_viewPubSubTypes.h"

#include "app/dds_wait.hpp"
#include "app/foxglove_server.hpp"
#include "app/ground_client.hpp"
#include "dds/conversions.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"
#include "foxglove/scene.hpp"
#include "foxglove/view_channels.hpp"
#include "mission/command.hpp"

namespace mcq::ground::app {

namespace fg = ground::foxglove;

namespace {

using Channel = fg::ViewChannel;
constexpr Channel kPose = fg::kViewPose, kTf = fg::kViewTf, kLidar = fg::kViewLidar, kMap = fg::kViewMap,
                  kTrajectory = fg::kViewTrajectory, kGoal = fg::kViewGoal,
                  kFrontiersDirect = fg::kViewFrontiersDirect, kFrontiersIndirect = fg::kViewFrontiersIndirect,
                  kPath = fg::kViewPath, kStatus = fg::kViewStatus;

constexpr const char* kWorld = "world";
constexpr const char* kBody = "body";

bool finite(const msg::Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
bool finite(const msg::Quat& q) {
  return std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z());
}
bool finite(const msg::Point3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }
fg::Vec3 vec(const msg::Vec3& v) { return {v.x(), v.y(), v.z()}; }
fg::Vec3 vec(const msg::Point3f& p) { return {p.x(), p.y(), p.z()}; }

// A rate limit on the wall clock (the view's own pacing; nothing of the mission).
class Every {
 public:
  explicit Every(double hz) : period_(hz > 0.0 ? 1.0 / hz : 0.0) {}
  bool due(Clock::time_point now) {
    if (std::chrono::duration<double>(now - last_).count() < period_) return false;
    last_ = now;
    return true;
  }

 private:
  double period_;
  Clock::time_point last_{};
};

// The flight's frontier set as spheres of one colour (an empty set clears the channel).
std::string frontierScene(std::int64_t t_ns, const std::string& id, const std::vector<msg::Point3f>& points,
                          const fg::Color& color) {
  fg::SceneEntity e;
  e.id = id;
  e.frame_id = kWorld;
  e.sphere_diameter_m = 0.8;
  e.sphere_color = color;
  for (const auto& p : points)
    if (finite(p)) e.sphere_centres.push_back(vec(p));
  return fg::sceneUpdate(t_ns, {e}, true);
}

}  // namespace

Outcome runView(const ViewConfig& config, const std::atomic<bool>& stop, std::FILE* out) {
  std::optional<FoxgloveServer> server;
  try {
    FoxgloveServerConfig sc;
    sc.host = config.host;
    sc.port = config.port;
    server.emplace(sc, fg::viewChannels());
  } catch (const BadAddress& e) {
    return {kExitBadInput, e.what()};
  } catch (const std::exception& e) {
    return {kExitFailed, e.what()};
  }
  std::fprintf(out, "view: Foxglove WebSocket on ws://%s:%d (Foxglove: Open connection -> Foxglove WebSocket; docs/foxglove.md)\n",
               config.host.c_str(), server->port());
  std::fflush(out);

  dds::Node node(defaultIssuer() + "-view", config.domain_id, dds::topology::Process::Ground);
  auto state_r = node.reader(dds::topics::kVehicleStateView);
  auto scan_r = node.reader(dds::topics::kLidarView);
  auto status_r = node.reader(dds::topics::kStatus);
  auto frontiers_r = node.reader(dds::topics::kViewFrontiers);
  auto path_r = node.reader(dds::topics::kViewPath);
  auto map_r = node.reader(dds::topics::kViewMap);

  msg::VehicleState state;
  msg::LidarScan scan;
  msg::MissionStatus status;
  msg::FrontierSets frontiers;
  msg::PlannedPath path;
  msg::MapCells map;
  Every pose_every(config.pose_hz), scan_every(config.scan_hz), trajectory_every(config.trajectory_hz);
  std::vector<fg::Pose> trajectory;
  bool trajectory_changed = false;
  std::int64_t last_state_ns = 0;
  fg::Pose last_pose;
  std::uint64_t rejected = 0;
  constexpr std::size_t kMaxTrajectory = 20000;  // then every second pose is dropped
  const auto deadline = config.timeout_s > 0.0 ? deadlineAfter(config.timeout_s) : Clock::time_point::max();
  std::optional<Clock::time_point> ended_at;
  const fg::Color green{0.1, 0.85, 0.2, 0.9}, orange{1.0, 0.55, 0.0, 0.9};

  // A peer that is there but never matches (dds/node.hpp, rejoin): a new
  // participant of ours matches it afresh.
  dds::RejoinWatch rejoin_watch(std::chrono::milliseconds(static_cast<long long>(config.rejoin_after_s * 1000.0)));
  while (!stop.load()) {
    if (config.rejoin_after_s > 0.0 && rejoin_watch.due(state_r.matched() > 0 && status_r.matched() > 0)) {
      node.rejoin();
      std::fprintf(out, "view: the simulator's state or the flight's status not matched for %.0f s: joined the DDS "
                        "domain again (%d so far)\n",
                   config.rejoin_after_s, node.rejoins());
      std::fflush(out);
    }
    const auto now = Clock::now();
    if (now >= deadline) break;
    if (ended_at && std::chrono::duration<double>(now - *ended_at).count() > 3.0) break;

    // Vehicle state: pose, the world -> body transform, the trajectory flown.
    bool fresh_state = false;
    while (state_r.take(state)) {
      const auto& q = state.q_WB();
      if (!state.valid() || !finite(state.p_W()) || !finite(q) ||
          std::abs(std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z()) - 1.0) > 1e-3) {
        ++rejected;
        continue;
      }
      fresh_state = true;
      last_state_ns = state.stamp().t_ns();
      const fg::Vec3 p = vec(state.p_W());
      last_pose = {p, {state.q_WB().w(), state.q_WB().x(), state.q_WB().y(), state.q_WB().z()}};
      if (trajectory.empty() ||
          std::hypot(p.x - trajectory.back().position.x, p.y - trajectory.back().position.y,
                     p.z - trajectory.back().position.z) >= config.trajectory_step_m) {
        trajectory.push_back({p, {}});
        trajectory_changed = true;
        if (trajectory.size() > kMaxTrajectory) {
          std::vector<fg::Pose> kept;
          for (std::size_t i = 0; i < trajectory.size(); i += 2) kept.push_back(trajectory[i]);
          trajectory.swap(kept);
        }
      }
    }
    if (fresh_state && pose_every.due(now)) {
      // The newest valid sample (an invalid one after it was skipped).
      const auto t = last_state_ns;
      server->publish(kTf, static_cast<std::uint64_t>(t),
                      fg::frameTransform(t, kWorld, kBody, last_pose.position, last_pose.orientation));
      server->publish(kPose, static_cast<std::uint64_t>(t), fg::poseInFrame(t, kWorld, last_pose));
    }
    if (trajectory_changed && trajectory_every.due(now)) {
      server->publish(kTrajectory, static_cast<std::uint64_t>(last_state_ns),
                      fg::posesInFrame(last_state_ns, kWorld, trajectory));
      trajectory_changed = false;
    }

    // The newest scan, in the body frame at the lidar's mount.
    bool fresh_scan = false;
    while (scan_r.take(scan)) fresh_scan = true;
    if (fresh_scan && server->subscribed(kLidar) && scan_every.due(now)) {
      if (!finite(scan.p_B_L())) {
        ++rejected;
      } else {
        std::vector<fg::Point3f> pts;
        pts.reserve(scan.points().size());
        for (const auto& p : scan.points()) pts.push_back({p.x(), p.y(), p.z()});
        const auto t = scan.stamp().t_ns();
        server->publish(kLidar, static_cast<std::uint64_t>(t),
                        fg::pointCloud(t, kBody, {vec(scan.p_B_L()), {}}, pts));
      }
    }

    // Mission status: the status channel and the goal.
    while (status_r.take(status)) {
      const auto t = status.stamp().t_ns();
      fg::StatusView s;
      s.t_ns = t;
      s.phase = mission::toString(dds::phaseFromMsg(status.phase()));
      s.mission_time_s = status.mission_time_s();
      s.time_budget_s = status.time_budget_s();
      s.explored_volume_m3 = status.explored_volume_m3();
      s.battery_soc = status.battery_soc();
      s.energy_used_J = status.energy_used_J();
      s.power_W = status.power_W();
      s.distance_from_base_m = status.distance_from_base_m();
      s.forward_speed_m_s = status.forward_speed_m_s();
      s.frontiers_direct = status.frontiers_direct();
      s.frontiers_indirect = status.frontiers_indirect();
      s.repositions = status.repositions();
      s.goal_valid = status.goal_valid() && finite(status.goal_W());
      s.goal_kind = status.goal_kind();
      s.reason = status.reason();
      s.rejected_samples = status.rejected_samples();
      server->publish(kStatus, static_cast<std::uint64_t>(t), fg::missionStatus(s));
      fg::SceneEntity goal;
      goal.id = "goal";
      goal.frame_id = kWorld;
      goal.sphere_diameter_m = 1.0;
      goal.sphere_color = {0.2, 0.5, 1.0, 0.9};
      if (s.goal_valid) goal.sphere_centres.push_back(vec(status.goal_W()));
      server->publish(kGoal, static_cast<std::uint64_t>(t), fg::sceneUpdate(t, {goal}, true));
      if (config.until_end && !ended_at &&
          (status.phase() == msg::PHASE_LANDED || status.phase() == msg::PHASE_ABORTED) &&
          status.mission_time_s() > 0.0)
        ended_at = now;
    }

    // The flight's view topics.
    while (frontiers_r.take(frontiers)) {
      const auto t = frontiers.stamp().t_ns();
      server->publish(kFrontiersDirect, static_cast<std::uint64_t>(t),
                      frontierScene(t, "direct", frontiers.direct_W(), green));
      server->publish(kFrontiersIndirect, static_cast<std::uint64_t>(t),
                      frontierScene(t, "indirect", frontiers.indirect_W(), orange));
    }
    while (path_r.take(path)) {
      const auto t = path.stamp().t_ns();
      fg::SceneEntity e;
      e.id = "path";
      e.frame_id = kWorld;
      e.line_thickness_m = 0.15;
      e.line_color = {1.0, 0.1, 0.8, 1.0};
      for (const auto& p : path.path_W())
        if (finite(p)) e.line_points.push_back(vec(p));
      server->publish(kPath, static_cast<std::uint64_t>(t), fg::sceneUpdate(t, {e}, true));
    }
    while (map_r.take(map)) {
      const auto t = map.stamp().t_ns();
      std::vector<fg::Point3f> pts;
      pts.reserve(map.centres_W().size());
      for (const auto& p : map.centres_W()) pts.push_back({p.x(), p.y(), p.z()});
      server->publish(kMap, static_cast<std::uint64_t>(t), fg::pointCloud(t, kWorld, {}, pts));
    }
    // Polled at 50 Hz: the state comes at 200 Hz of mission time (faster in
    // lockstep) and the view needs only the newest.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "view: stopped (%llu samples refused as invalid or not finite, %llu messages not sent to a backed-up client)",
                static_cast<unsigned long long>(rejected), static_cast<unsigned long long>(server->dropped()));
  return {kExitOk, buf};
}

}  // namespace mcq::ground::app
