#pragma once
// The channels of the live view (mcq_ground view, docs/foxglove.md): topic
// and schema of each, in advertised order (ids 1..). docs/foxglove.md's
// channel table and docs/foxglove-layout.json name these topics
// (tests/ground/foxglove checks both).
#include <cstdint>
#include <vector>

#include "foxglove/protocol.hpp"
#include "foxglove/scene.hpp"

namespace mcq::ground::foxglove {

enum ViewChannel : std::uint32_t {
  kViewPose = 1,          // /mcq/vehicle/pose        foxglove.PoseInFrame (world)
  kViewTf,                // /mcq/tf                  foxglove.FrameTransform world -> body
  kViewLidar,             // /mcq/lidar               foxglove.PointCloud (body, at the lidar's mount)
  kViewMap,               // /mcq/map/occupied        foxglove.PointCloud (world): occupied cubes
  kViewTrajectory,        // /mcq/trajectory          foxglove.PosesInFrame (world)
  kViewGoal,              // /mcq/goal                foxglove.SceneUpdate: a sphere
  kViewFrontiersDirect,   // /mcq/frontiers/direct    foxglove.SceneUpdate: spheres (green)
  kViewFrontiersIndirect, // /mcq/frontiers/indirect  foxglove.SceneUpdate: spheres (orange)
  kViewPath,              // /mcq/path                foxglove.SceneUpdate: a line strip
  kViewStatus,            // /mcq/status              mcq.MissionStatus
};

struct ViewChannelSpec {
  ViewChannel id;
  const char* topic;
  Schema schema;
};
inline constexpr ViewChannelSpec kViewChannels[] = {
    {kViewPose, "/mcq/vehicle/pose", Schema::PoseInFrame},
    {kViewTf, "/mcq/tf", Schema::FrameTransform},
    {kViewLidar, "/mcq/lidar", Schema::PointCloud},
    {kViewMap, "/mcq/map/occupied", Schema::PointCloud},
    {kViewTrajectory, "/mcq/trajectory", Schema::PosesInFrame},
    {kViewGoal, "/mcq/goal", Schema::SceneUpdate},
    {kViewFrontiersDirect, "/mcq/frontiers/direct", Schema::SceneUpdate},
    {kViewFrontiersIndirect, "/mcq/frontiers/indirect", Schema::SceneUpdate},
    {kViewPath, "/mcq/path", Schema::SceneUpdate},
    {kViewStatus, "/mcq/status", Schema::MissionStatus},
};

// The advertised channels (JSON encoding, jsonschema schemas).
inline std::vector<Channel> viewChannels() {
  std::vector<Channel> list;
  for (const auto& s : kViewChannels) {
    Channel c;
    c.id = s.id;
    c.topic = s.topic;
    c.schema_name = schemaName(s.schema);
    c.schema = schemaText(s.schema);
    list.push_back(std::move(c));
  }
  return list;
}

}  // namespace mcq::ground::foxglove
