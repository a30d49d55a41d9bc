#include "foxglove/scene.hpp"

#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

namespace mcq::ground::foxglove {

using nlohmann::json;

std::string base64Encode(const void* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= size; i += 3) {
    const std::uint32_t v = (std::uint32_t{p[i]} << 16) | (std::uint32_t{p[i + 1]} << 8) | p[i + 2];
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
    out.push_back(kAlphabet[v & 63]);
  }
  if (const std::size_t rest = size - i; rest > 0) {
    std::uint32_t v = std::uint32_t{p[i]} << 16;
    if (rest == 2) v |= std::uint32_t{p[i + 1]} << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

namespace {

json timeJson(std::int64_t t_ns) {
  if (t_ns < 0) t_ns = 0;  // foxglove time is unsigned
  return {{"sec", t_ns / 1000000000}, {"nsec", t_ns % 1000000000}};
}
json vec3Json(const Vec3& v) { return {{"x", v.x}, {"y", v.y}, {"z", v.z}}; }
json quatJson(const Quat& q) { return {{"x", q.x}, {"y", q.y}, {"z", q.z}, {"w", q.w}}; }
json poseJson(const Pose& p) { return {{"position", vec3Json(p.position)}, {"orientation", quatJson(p.orientation)}}; }
json colorJson(const Color& c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }

// Little-endian float32 into a byte buffer (the machine is little-endian;
// memcpy keeps the bit pattern).
void putFloat(std::string& buf, float f) {
  static_assert(sizeof(float) == 4);
  char b[4];
  std::memcpy(b, &f, 4);
  buf.append(b, 4);
}

}  // namespace

std::string pointCloud(std::int64_t t_ns, const std::string& frame_id, const Pose& pose,
                       const std::vector<Point3f>& points) {
  std::string packed;
  packed.reserve(points.size() * 12);
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    putFloat(packed, p.x);
    putFloat(packed, p.y);
    putFloat(packed, p.z);
  }
  constexpr int kFloat32 = 7;  // foxglove.NumericType FLOAT32
  json j{{"timestamp", timeJson(t_ns)},
         {"frame_id", frame_id},
         {"pose", poseJson(pose)},
         {"point_stride", 12},
         {"fields",
          json::array({{{"name", "x"}, {"offset", 0}, {"type", kFloat32}},
                       {{"name", "y"}, {"offset", 4}, {"type", kFloat32}},
                       {{"name", "z"}, {"offset", 8}, {"type", kFloat32}}})},
         {"data", base64Encode(packed.data(), packed.size())}};
  return j.dump();
}

std::string frameTransform(std::int64_t t_ns, const std::string& parent, const std::string& child,
                           const Vec3& translation, const Quat& rotation) {
  return json{{"timestamp", timeJson(t_ns)},
              {"parent_frame_id", parent},
              {"child_frame_id", child},
              {"translation", vec3Json(translation)},
              {"rotation", quatJson(rotation)}}
      .dump();
}

std::string poseInFrame(std::int64_t t_ns, const std::string& frame_id, const Pose& pose) {
  return json{{"timestamp", timeJson(t_ns)}, {"frame_id", frame_id}, {"pose", poseJson(pose)}}.dump();
}

std::string posesInFrame(std::int64_t t_ns, const std::string& frame_id, const std::vector<Pose>& poses) {
  json list = json::array();
  for (const auto& p : poses) list.push_back(poseJson(p));
  return json{{"timestamp", timeJson(t_ns)}, {"frame_id", frame_id}, {"poses", list}}.dump();
}

std::string sceneUpdate(std::int64_t t_ns, const std::vector<SceneEntity>& entities, bool delete_all) {
  json deletions = json::array();
  constexpr int kDeleteAll = 1;     // foxglove.SceneEntityDeletionType ALL
  constexpr int kLineStrip = 0;     // foxglove.LinePrimitiveType LINE_STRIP
  if (delete_all) deletions.push_back({{"timestamp", timeJson(t_ns)}, {"type", kDeleteAll}, {"id", ""}});
  json list = json::array();
  for (const auto& e : entities) {
    json spheres = json::array();
    for (const auto& c : e.sphere_centres)
      spheres.push_back({{"pose", poseJson({c, Quat{}})},
                         {"size", vec3Json({e.sphere_diameter_m, e.sphere_diameter_m, e.sphere_diameter_m})},
                         {"color", colorJson(e.sphere_color)}});
    json lines = json::array();
    if (e.line_points.size() >= 2) {
      json pts = json::array();
      for (const auto& p : e.line_points) pts.push_back(vec3Json(p));
      lines.push_back({{"type", kLineStrip},
                       {"pose", poseJson({})},
                       {"thickness", e.line_thickness_m},
                       {"scale_invariant", false},
                       {"points", pts},
                       {"color", colorJson(e.line_color)},
                       {"colors", json::array()},
                       {"indices", json::array()}});
    }
    list.push_back({{"timestamp", timeJson(t_ns)},
                    {"frame_id", e.frame_id},
                    {"id", e.id},
                    {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                    {"frame_locked", false},
                    {"metadata", json::array()},
                    {"arrows", json::array()},
                    {"cubes", json::array()},
                    {"spheres", spheres},
                    {"cylinders", json::array()},
                    {"lines", lines},
                    {"triangles", json::array()},
                    {"texts", json::array()},
                    {"models", json::array()}});
  }
  return json{{"deletions", deletions}, {"entities", list}}.dump();
}

std::string missionStatus(const StatusView& s) {
  return json{{"timestamp", timeJson(s.t_ns)},
              {"phase", s.phase},
              {"mission_time_s", s.mission_time_s},
              {"time_budget_s", s.time_budget_s},
              {"explored_volume_m3", s.explored_volume_m3},
              {"battery_soc", s.battery_soc},
              {"battery_percent", 100.0 * s.battery_soc},
              {"energy_used_J", s.energy_used_J},
              {"power_W", s.power_W},
              {"distance_from_base_m", s.distance_from_base_m},
              {"forward_speed_m_s", s.forward_speed_m_s},
              {"frontiers_direct", s.frontiers_direct},
              {"frontiers_indirect", s.frontiers_indirect},
              {"repositions", s.repositions},
              {"goal_valid", s.goal_valid},
              {"goal_kind", s.goal_kind},
              {"reason", s.reason},
              {"rejected_samples", s.rejected_samples}}
      .dump();
}

// ---- JSON schemas of the channels (the fields written above) ---------------

namespace {
json object(const std::string& title, json properties) {
  json j{{"type", "object"}, {"properties", std::move(properties)}};
  if (!title.empty()) j["title"] = title;
  return j;
}
json number() { return {{"type", "number"}}; }
json integer() { return {{"type", "integer"}}; }
json string() { return {{"type", "string"}}; }
json boolean() { return {{"type", "boolean"}}; }
json arrayOf(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json timeSchema() {
  return object("time", {{"sec", {{"type", "integer"}, {"minimum", 0}}},
                         {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
json vec3Schema() { return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
json quatSchema() {
  return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
json poseSchema() { return object("foxglove.Pose", {{"position", vec3Schema()}, {"orientation", quatSchema()}}); }
json colorSchema() {
  return object("foxglove.Color", {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
}
json withTitle(json j, const std::string& title) {
  j["title"] = title;
  return j;
}
}  // namespace

std::string schemaName(Schema s) {
  switch (s) {
    case Schema::PointCloud: return "foxglove.PointCloud";
    case Schema::FrameTransform: return "foxglove.FrameTransform";
    case Schema::PoseInFrame: return "foxglove.PoseInFrame";
    case Schema::PosesInFrame: return "foxglove.PosesInFrame";
    case Schema::SceneUpdate: return "foxglove.SceneUpdate";
    case Schema::MissionStatus: return kStatusSchemaName;
  }
  return "";
}

std::string schemaText(Schema s) {
  json j;
  switch (s) {
    case Schema::PointCloud:
      j = object("foxglove.PointCloud",
                 {{"timestamp", timeSchema()},
                  {"frame_id", string()},
                  {"pose", poseSchema()},
                  {"point_stride", {{"type", "integer"}, {"minimum", 0}}},
                  {"fields", arrayOf(object("foxglove.PackedElementField",
                                            {{"name", string()},
                                             {"offset", {{"type", "integer"}, {"minimum", 0}}},
                                             {"type", integer()}}))},
                  {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}});
      break;
    case Schema::FrameTransform:
      j = object("foxglove.FrameTransform", {{"timestamp", timeSchema()},
                                             {"parent_frame_id", string()},
                                             {"child_frame_id", string()},
                                             {"translation", vec3Schema()},
                                             {"rotation", quatSchema()}});
      break;
    case Schema::PoseInFrame:
      j = object("foxglove.PoseInFrame", {{"timestamp", timeSchema()}, {"frame_id", string()}, {"pose", poseSchema()}});
      break;
    case Schema::PosesInFrame:
      j = object("foxglove.PosesInFrame",
                 {{"timestamp", timeSchema()}, {"frame_id", string()}, {"poses", arrayOf(poseSchema())}});
      break;
    case Schema::SceneUpdate: {
      const json sphere = object("foxglove.SpherePrimitive",
                                 {{"pose", poseSchema()}, {"size", vec3Schema()}, {"color", colorSchema()}});
      const json line = object("foxglove.LinePrimitive", {{"type", integer()},
                                                          {"pose", poseSchema()},
                                                          {"thickness", number()},
                                                          {"scale_invariant", boolean()},
                                                          {"points", arrayOf(withTitle(vec3Schema(), "foxglove.Point3"))},
                                                          {"color", colorSchema()},
                                                          {"colors", arrayOf(colorSchema())},
                                                          {"indices", arrayOf(integer())}});
      const json entity = object("foxglove.SceneEntity", {{"timestamp", timeSchema()},
                                                          {"frame_id", string()},
                                                          {"id", string()},
                                                          {"lifetime", object("duration", {{"sec", integer()}, {"nsec", integer()}})},
                                                          {"frame_locked", boolean()},
                                                          {"metadata", arrayOf(object("foxglove.KeyValuePair", {{"key", string()}, {"value", string()}}))},
                                                          {"arrows", arrayOf(object("", {}))},
                                                          {"cubes", arrayOf(object("", {}))},
                                                          {"spheres", arrayOf(sphere)},
                                                          {"cylinders", arrayOf(object("", {}))},
                                                          {"lines", arrayOf(line)},
                                                          {"triangles", arrayOf(object("", {}))},
                                                          {"texts", arrayOf(object("", {}))},
                                                          {"models", arrayOf(object("", {}))}});
      const json deletion = object("foxglove.SceneEntityDeletion",
                                   {{"timestamp", timeSchema()}, {"type", integer()}, {"id", string()}});
      j = object("foxglove.SceneUpdate", {{"deletions", arrayOf(deletion)}, {"entities", arrayOf(entity)}});
      break;
    }
    case Schema::MissionStatus:
      j = object(kStatusSchemaName, {{"timestamp", timeSchema()},
                                     {"phase", string()},
                                     {"mission_time_s", number()},
                                     {"time_budget_s", number()},
                                     {"explored_volume_m3", number()},
                                     {"battery_soc", number()},
                                     {"battery_percent", number()},
                                     {"energy_used_J", number()},
                                     {"power_W", number()},
                                     {"distance_from_base_m", number()},
                                     {"forward_speed_m_s", number()},
                                     {"frontiers_direct", integer()},
                                     {"frontiers_indirect", integer()},
                                     {"repositions", integer()},
                                     {"goal_valid", boolean()},
                                     {"goal_kind", string()},
                                     {"reason", string()},
                                     {"rejected_samples", integer()}});
      break;
  }
  return j.dump();
}

}  // namespace mcq::ground::foxglove
