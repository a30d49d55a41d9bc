#pragma once
// Foxglove's well-known message schemas (https://github.com/foxglove/schemas)
// in their JSON encoding, from plain values: foxglove.PointCloud (packed
// float32 x, y, z in base64 `data`), foxglove.FrameTransform,
// foxglove.PoseInFrame, foxglove.PosesInFrame, foxglove.SceneUpdate (spheres,
// line strips), and the JSON schema text each channel advertises. Plus the
// mission status of this project as a JSON message of its own schema. No DDS:
// ground/app/viewer.cpp fills these from the topics (docs/foxglove.md).
#include <cstdint>
#include <string>
#include <vector>

namespace mcq::ground::foxglove {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
struct Quat {  // unit quaternion
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};
struct Pose {
  Vec3 position;
  Quat orientation;
};
struct Color {
  double r = 1.0, g = 1.0, b = 1.0, a = 1.0;
};
struct Point3f {
  float x = 0.0f, y = 0.0f, z = 0.0f;
};

// RFC 4648 base64 with padding.
std::string base64Encode(const void* data, std::size_t size);

// foxglove.PointCloud: `points` packed as float32 x, y, z (12 bytes a point,
// little-endian), in frame `frame_id` at `pose`. Non-finite points are left out.
std::string pointCloud(std::int64_t t_ns, const std::string& frame_id, const Pose& pose,
                       const std::vector<Point3f>& points);
// foxglove.FrameTransform: `child` in `parent` (the child's origin and
// axes in parent coordinates).
std::string frameTransform(std::int64_t t_ns, const std::string& parent, const std::string& child,
                           const Vec3& translation, const Quat& rotation);
// foxglove.PoseInFrame.
std::string poseInFrame(std::int64_t t_ns, const std::string& frame_id, const Pose& pose);
// foxglove.PosesInFrame (e.g. the trajectory flown).
std::string posesInFrame(std::int64_t t_ns, const std::string& frame_id, const std::vector<Pose>& poses);

// One entity of a foxglove.SceneUpdate: spheres at `sphere_centres` (one
// colour and diameter) and / or one line strip through `line_points`.
struct SceneEntity {
  std::string id;
  std::string frame_id;
  std::vector<Vec3> sphere_centres;
  double sphere_diameter_m = 0.5;
  Color sphere_color;
  std::vector<Vec3> line_points;
  double line_thickness_m = 0.1;
  Color line_color;
};
// foxglove.SceneUpdate replacing the entities of the same ids; `delete_all`
// first removes every entity of the channel (an empty set then draws nothing).
std::string sceneUpdate(std::int64_t t_ns, const std::vector<SceneEntity>& entities, bool delete_all = false);

// The mission status as JSON (schema kStatusSchemaName).
struct StatusView {
  std::int64_t t_ns = 0;
  std::string phase;
  double mission_time_s = 0.0;
  double time_budget_s = 0.0;
  double explored_volume_m3 = 0.0;
  double battery_soc = 0.0;  // 0..1
  double energy_used_J = 0.0;
  double power_W = 0.0;
  double distance_from_base_m = 0.0;
  double forward_speed_m_s = 0.0;
  unsigned frontiers_direct = 0;
  unsigned frontiers_indirect = 0;
  unsigned repositions = 0;
  bool goal_valid = false;
  std::string goal_kind;
  std::string reason;
  unsigned rejected_samples = 0;
};
inline constexpr const char* kStatusSchemaName = "mcq.MissionStatus";
std::string missionStatus(const StatusView& s);

// The JSON schema (jsonschema text) of each kind a channel advertises.
enum class Schema { PointCloud, FrameTransform, PoseInFrame, PosesInFrame, SceneUpdate, MissionStatus };
std::string schemaName(Schema s);  // "foxglove.PointCloud", ..., "mcq.MissionStatus"
std::string schemaText(Schema s);

}  // namespace mcq::ground::foxglove
