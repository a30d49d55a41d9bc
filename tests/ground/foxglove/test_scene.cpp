// Foxglove's well-known schemas in JSON (ground/foxglove/scene.hpp): the
// fields each message carries, the point cloud's packed data decoded back,
// and each channel's schema naming the fields the messages have.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

#include "foxglove/scene.hpp"

namespace fg = mcq::ground::foxglove;
using nlohmann::json;

namespace {
// A decoder written apart from the encoder (RFC 4648 alphabet), for the round trip.
std::string base64Decode(const std::string& in) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned value = 0;
  int bits = 0;
  for (char c : in) {
    if (c == '=') break;
    const auto pos = alphabet.find(c);
    if (pos == std::string::npos) ADD_FAILURE() << "not base64: " << c;
    value = (value << 6) | static_cast<unsigned>(pos);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((value >> bits) & 0xFFu));
    }
  }
  return out;
}
}  // namespace

TEST(FoxgloveScene, Base64OfTheRfcVectors) {
  const auto b64 = [](const char* s) { return fg::base64Encode(s, std::strlen(s)); };
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
  const unsigned char high[] = {0xFF, 0xFE, 0x00};
  EXPECT_EQ(fg::base64Encode(high, 3), "//4A");
}

TEST(FoxgloveScene, PointCloudPacksFloat32XyzAndDropsNonFinitePoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<fg::Point3f> pts{{1.0f, -2.5f, 3.25f}, {nan, 0.0f, 0.0f}, {0.0f, 0.0f, 1e3f}};
  const json j = json::parse(fg::pointCloud(1'500'000'123, "body", {{0.1, 0.0, -0.2}, {}}, pts));
  EXPECT_EQ(j["timestamp"]["sec"], 1);
  EXPECT_EQ(j["timestamp"]["nsec"], 500000123);
  EXPECT_EQ(j["frame_id"], "body");
  EXPECT_DOUBLE_EQ(j["pose"]["position"]["x"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["pose"]["position"]["z"].get<double>(), -0.2);
  EXPECT_DOUBLE_EQ(j["pose"]["orientation"]["w"].get<double>(), 1.0);
  EXPECT_EQ(j["point_stride"], 12);
  ASSERT_EQ(j["fields"].size(), 3u);
  const char* names[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(j["fields"][i]["name"], names[i]);
    EXPECT_EQ(j["fields"][i]["offset"], 4 * i);
    EXPECT_EQ(j["fields"][i]["type"], 7);  // FLOAT32
  }
  const std::string data = base64Decode(j["data"].get<std::string>());
  ASSERT_EQ(data.size(), 2u * 12u);
  float f[6];
  std::memcpy(f, data.data(), sizeof f);
  EXPECT_EQ(f[0], 1.0f);
  EXPECT_EQ(f[1], -2.5f);
  EXPECT_EQ(f[2], 3.25f);
  EXPECT_EQ(f[3], 0.0f);
  EXPECT_EQ(f[5], 1e3f);
}

TEST(FoxgloveScene, FrameTransformAndPoses) {
  const fg::Quat q{0.7071067811865476, 0.0, 0.0, 0.7071067811865476};
  const json t = json::parse(fg::frameTransform(2'000'000'000, "world", "body", {1, 2, 3}, q));
  EXPECT_EQ(t["timestamp"]["sec"], 2);
  EXPECT_EQ(t["timestamp"]["nsec"], 0);
  EXPECT_EQ(t["parent_frame_id"], "world");
  EXPECT_EQ(t["child_frame_id"], "body");
  EXPECT_EQ(t["translation"]["y"], 2.0);
  EXPECT_DOUBLE_EQ(t["rotation"]["z"].get<double>(), q.z);
  EXPECT_DOUBLE_EQ(t["rotation"]["w"].get<double>(), q.w);
  const json p = json::parse(fg::poseInFrame(5, "world", {{4, 5, 6}, q}));
  EXPECT_EQ(p["frame_id"], "world");
  EXPECT_EQ(p["pose"]["position"]["x"], 4.0);
  EXPECT_EQ(p["timestamp"]["nsec"], 5);
  const json ps = json::parse(fg::posesInFrame(5, "world", {{{0, 0, 0}, {}}, {{1, 0, 0}, {}}}));
  ASSERT_EQ(ps["poses"].size(), 2u);
  EXPECT_EQ(ps["poses"][1]["position"]["x"], 1.0);
  // Foxglove time is unsigned: a negative stamp is clamped to 0.
  EXPECT_EQ(json::parse(fg::poseInFrame(-5, "world", {}))["timestamp"]["sec"], 0);
}

TEST(FoxgloveScene, SceneUpdateWithSpheresALineStripAndDeleteAll) {
  fg::SceneEntity e;
  e.id = "direct";
  e.frame_id = "world";
  e.sphere_centres = {{1, 2, 3}, {4, 5, 6}};
  e.sphere_diameter_m = 0.8;
  e.sphere_color = {0.0, 1.0, 0.0, 0.5};
  e.line_points = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  const json j = json::parse(fg::sceneUpdate(7, {e}, true));
  ASSERT_EQ(j["deletions"].size(), 1u);
  EXPECT_EQ(j["deletions"][0]["type"], 1);  // ALL
  ASSERT_EQ(j["entities"].size(), 1u);
  const json& en = j["entities"][0];
  EXPECT_EQ(en["id"], "direct");
  EXPECT_EQ(en["frame_id"], "world");
  ASSERT_EQ(en["spheres"].size(), 2u);
  EXPECT_EQ(en["spheres"][1]["pose"]["position"]["z"], 6.0);
  EXPECT_EQ(en["spheres"][0]["size"]["x"], 0.8);
  EXPECT_EQ(en["spheres"][0]["color"]["g"], 1.0);
  ASSERT_EQ(en["lines"].size(), 1u);
  EXPECT_EQ(en["lines"][0]["type"], 0);  // LINE_STRIP
  EXPECT_EQ(en["lines"][0]["points"].size(), 3u);
  for (const char* k : {"arrows", "cubes", "cylinders", "triangles", "texts", "models", "metadata"})
    EXPECT_TRUE(en[k].is_array() && en[k].empty()) << k;
  // One point is no line; without delete_all there is no deletion.
  e.line_points = {{0, 0, 0}};
  const json one = json::parse(fg::sceneUpdate(7, {e}, false));
  EXPECT_TRUE(one["deletions"].empty());
  EXPECT_TRUE(one["entities"][0]["lines"].empty());
}

TEST(FoxgloveScene, MissionStatusCarriesPhaseVolumeAndBattery) {
  fg::StatusView s;
  s.t_ns = 3'000'000'000;
  s.phase = "explore";
  s.explored_volume_m3 = 1234.5;
  s.battery_soc = 0.8;
  s.frontiers_direct = 3;
  s.frontiers_indirect = 9;
  const json j = json::parse(fg::missionStatus(s));
  EXPECT_EQ(j["phase"], "explore");
  EXPECT_EQ(j["explored_volume_m3"], 1234.5);
  EXPECT_DOUBLE_EQ(j["battery_percent"].get<double>(), 80.0);
  EXPECT_EQ(j["frontiers_direct"], 3);
  EXPECT_EQ(j["frontiers_indirect"], 9);
  EXPECT_EQ(j["timestamp"]["sec"], 3);
}

// Each channel's schema is a JSON schema titled with the well-known name whose
// properties are exactly the fields its messages carry.
TEST(FoxgloveScene, SchemasNameTheFieldsOfTheirMessages) {
  const auto keys = [](const json& obj) {
    std::vector<std::string> k;
    for (auto it = obj.begin(); it != obj.end(); ++it) k.push_back(it.key());
    return k;
  };
  const fg::StatusView status;
  fg::SceneEntity e;
  e.id = "x";
  const struct {
    fg::Schema schema;
    const char* name;
    std::string message;
  } cases[] = {
      {fg::Schema::PointCloud, "foxglove.PointCloud", fg::pointCloud(0, "w", {}, {})},
      {fg::Schema::FrameTransform, "foxglove.FrameTransform", fg::frameTransform(0, "a", "b", {}, {})},
      {fg::Schema::PoseInFrame, "foxglove.PoseInFrame", fg::poseInFrame(0, "w", {})},
      {fg::Schema::PosesInFrame, "foxglove.PosesInFrame", fg::posesInFrame(0, "w", {})},
      {fg::Schema::SceneUpdate, "foxglove.SceneUpdate", fg::sceneUpdate(0, {e}, true)},
      {fg::Schema::MissionStatus, "mcq.MissionStatus", fg::missionStatus(status)},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(fg::schemaName(c.schema), c.name);
    const json schema = json::parse(fg::schemaText(c.schema));
    EXPECT_EQ(schema["title"], c.name);
    EXPECT_EQ(schema["type"], "object");
    const json message = json::parse(c.message);
    EXPECT_EQ(keys(schema["properties"]), keys(message)) << c.name;
  }
  const json scene = json::parse(fg::schemaText(fg::Schema::SceneUpdate));
  const json entity = json::parse(fg::sceneUpdate(0, {e}, false))["entities"][0];
  EXPECT_EQ(keys(scene["properties"]["entities"]["items"]["properties"]), keys(entity));
}
