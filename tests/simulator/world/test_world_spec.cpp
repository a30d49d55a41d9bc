// World YAML loading and each rejection, by field name and line.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "world/mesh_io.hpp"
#include "world/world_spec.hpp"

using mcq::world::loadMesh;
using mcq::world::loadWorldYaml;
using mcq::world::parseWorldYaml;
using mcq::world::WorldError;
using mcq::world::WorldSpec;

namespace {

const std::string kWorlds = std::string(MCQ_SOURCE_DIR) + "/simulator/worlds/";

// A valid world; tests replace one line to break it.
const std::string kGood =
    "name: t\n"                                          // line 1
    "seed: 3\n"                                          // 2
    "roughness: 0.1\n"                                   // 3
    "boulders: 2\n"                                      // 4
    "nodes:\n"                                           // 5
    "  - {id: a, pos: [0, 0, 0]}\n"                      // 6
    "  - {id: b, pos: [20, 0, 0]}\n"                     // 7
    "tubes:\n"                                           // 8
    "  - {from: a, to: b, radius: [3.0, 2.0]}\n"         // 9
    "skylight: a\n"                                      // 10
    "start: {pos: [2, 0, 0], yaw: 0.5}\n";               // 11

std::string replaceLine(const std::string& text, const std::string& from, const std::string& to) {
  std::string s = text;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

// The error message for a broken text; fails the test if it loads.
std::string errorOf(const std::string& text) {
  try {
    parseWorldYaml(text, "test.yaml");
  } catch (const WorldError& e) {
    return e.what();
  }
  ADD_FAILURE() << "world loaded but should not:\n" << text;
  return "";
}

std::string tempPath(const std::string& name) { return std::string(MCQ_BINARY_DIR) + "/" + name; }

}  // namespace

TEST(WorldSpec, ParsesAllFields) {
  const WorldSpec w = parseWorldYaml(kGood);
  EXPECT_EQ(w.name, "t");
  EXPECT_EQ(w.seed, 3u);
  EXPECT_DOUBLE_EQ(w.roughness_m, 0.1);
  EXPECT_EQ(w.boulders, 2);
  ASSERT_EQ(w.nodes.size(), 2u);
  EXPECT_EQ(w.nodes[1].id, "b");
  EXPECT_DOUBLE_EQ(w.nodes[1].pos_W.x(), 20.0);
  ASSERT_EQ(w.tubes.size(), 1u);
  EXPECT_DOUBLE_EQ(w.tubes[0].radius_from_m, 3.0);
  EXPECT_DOUBLE_EQ(w.tubes[0].radius_to_m, 2.0);
  EXPECT_EQ(w.skylight, "a");
  EXPECT_DOUBLE_EQ(w.start_pos_W.x(), 2.0);
  EXPECT_DOUBLE_EQ(w.start_yaw_rad, 0.5);
}

TEST(WorldSpec, LoadsShippedWorlds) {
  const WorldSpec two = loadWorldYaml(kWorlds + "two-branch.yaml");
  EXPECT_EQ(two.name, "two-branch");
  EXPECT_EQ(two.seed, 7u);
  EXPECT_EQ(two.nodes.size(), 4u);
  EXPECT_EQ(two.tubes.size(), 3u);
  EXPECT_DOUBLE_EQ(two.tubes[1].radius_to_m, 3.0);
  EXPECT_EQ(two.skylight, "skylight");
  const WorldSpec lava = loadWorldYaml(kWorlds + "lava-tube.yaml");
  EXPECT_GE(lava.tubes.size(), 8u);
  const WorldSpec straight = loadWorldYaml(kWorlds + "straight.yaml");
  EXPECT_EQ(straight.tubes.size(), 1u);
}

TEST(WorldSpec, ScalarRadiusMeansBothEnds) {
  const WorldSpec w = parseWorldYaml(replaceLine(kGood, "radius: [3.0, 2.0]", "radius: 2.5"));
  EXPECT_DOUBLE_EQ(w.tubes[0].radius_from_m, 2.5);
  EXPECT_DOUBLE_EQ(w.tubes[0].radius_to_m, 2.5);
}

TEST(WorldSpec, RejectsUnknownNodeIdWithFieldAndLine) {
  const std::string msg = errorOf(replaceLine(kGood, "to: b,", "to: nowhere,"));
  EXPECT_NE(msg.find("tubes[0].to"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nowhere"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 9"), std::string::npos) << msg;
  const std::string sky = errorOf(replaceLine(kGood, "skylight: a", "skylight: c"));
  EXPECT_NE(sky.find("skylight"), std::string::npos) << sky;
  EXPECT_NE(sky.find("line 10"), std::string::npos) << sky;
}

TEST(WorldSpec, RejectsNonPositiveRadius) {
  for (const char* bad : {"radius: [0.0, 2.0]", "radius: [3.0, -1.0]", "radius: 0"}) {
    const std::string msg = errorOf(replaceLine(kGood, "radius: [3.0, 2.0]", bad));
    EXPECT_NE(msg.find("tubes[0].radius"), std::string::npos) << msg;
    EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("line 9"), std::string::npos) << msg;
  }
}

TEST(WorldSpec, RejectsStartOutsideEveryTube) {
  const std::string msg = errorOf(replaceLine(kGood, "pos: [2, 0, 0]", "pos: [2, 5, 0]"));
  EXPECT_NE(msg.find("start.pos"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 11"), std::string::npos) << msg;
  // Just inside the 3 m radius is fine; just outside is not.
  EXPECT_NO_THROW(parseWorldYaml(replaceLine(kGood, "pos: [2, 0, 0]", "pos: [2, 0, -2.6]")));
  EXPECT_THROW(parseWorldYaml(replaceLine(kGood, "pos: [2, 0, 0]", "pos: [2, 0, -3.2]")), WorldError);
}

TEST(WorldSpec, RejectsMissingFields) {
  EXPECT_NE(errorOf(replaceLine(kGood, "seed: 3\n", "")).find("missing field 'seed'"), std::string::npos);
  EXPECT_NE(errorOf(replaceLine(kGood, "boulders: 2\n", "")).find("missing field 'boulders'"), std::string::npos);
  const std::string pos = errorOf(replaceLine(kGood, "{id: b, pos: [20, 0, 0]}", "{id: b}"));
  EXPECT_NE(pos.find("missing field 'nodes[1].pos'"), std::string::npos) << pos;
  EXPECT_NE(pos.find("line 7"), std::string::npos) << pos;
  const std::string rad = errorOf(replaceLine(kGood, ", radius: [3.0, 2.0]", ""));
  EXPECT_NE(rad.find("missing field 'tubes[0].radius'"), std::string::npos) << rad;
  const std::string yaw = errorOf(replaceLine(kGood, ", yaw: 0.5", ""));
  EXPECT_NE(yaw.find("missing field 'start.yaw'"), std::string::npos) << yaw;
}

TEST(WorldSpec, RejectsMistypedFields) {
  const std::string seed = errorOf(replaceLine(kGood, "seed: 3", "seed: abc"));
  EXPECT_NE(seed.find("'seed' must be a non-negative integer"), std::string::npos) << seed;
  EXPECT_NE(seed.find("line 2"), std::string::npos) << seed;
  EXPECT_NE(errorOf(replaceLine(kGood, "seed: 3", "seed: -4")).find("'seed'"), std::string::npos);
  const std::string r = errorOf(replaceLine(kGood, "radius: [3.0, 2.0]", "radius: [big, 2.0]"));
  EXPECT_NE(r.find("tubes[0].radius[0]"), std::string::npos) << r;
  const std::string pos = errorOf(replaceLine(kGood, "pos: [20, 0, 0]", "pos: [20, 0]"));
  EXPECT_NE(pos.find("nodes[1].pos"), std::string::npos) << pos;
  EXPECT_NE(pos.find("3 numbers"), std::string::npos) << pos;
  const std::string nodes = errorOf(
      replaceLine(kGood, "nodes:\n  - {id: a, pos: [0, 0, 0]}\n  - {id: b, pos: [20, 0, 0]}\n", "nodes: 5\n"));
  EXPECT_NE(nodes.find("'nodes'"), std::string::npos) << nodes;
  const std::string b = errorOf(replaceLine(kGood, "boulders: 2", "boulders: [1]"));
  EXPECT_NE(b.find("'boulders' must be an integer"), std::string::npos) << b;
}

TEST(WorldSpec, RejectsOtherBadValues) {
  EXPECT_NE(errorOf(replaceLine(kGood, "boulders: 2", "boulders: -1")).find("'boulders'"), std::string::npos);
  EXPECT_NE(errorOf(replaceLine(kGood, "roughness: 0.1", "roughness: 1.9")).find("'roughness'"), std::string::npos);
  EXPECT_NE(errorOf(replaceLine(kGood, "to: b,", "to: a,")).find("same node"), std::string::npos);
  EXPECT_NE(errorOf(replaceLine(kGood, "{id: b, pos", "{id: a, pos")).find("duplicate node id"), std::string::npos);
  EXPECT_NE(errorOf(replaceLine(kGood, "pos: [20, 0, 0]", "pos: [0, 0, 0]")).find("zero length"),
            std::string::npos);
  EXPECT_NE(errorOf("name: [unclosed\n").find("YAML syntax error"), std::string::npos);
}

TEST(WorldSpec, RejectsEmptyAndUnreadableFiles) {
  const std::string empty = tempPath("world_spec_empty.yaml");
  { std::ofstream(empty) << "\n   \n"; }
  try {
    loadWorldYaml(empty);
    FAIL() << "empty file loaded";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(empty), std::string::npos) << e.what();
  }
  const std::string comments = tempPath("world_spec_comments.yaml");
  { std::ofstream(comments) << "# only a comment\n"; }
  EXPECT_THROW(loadWorldYaml(comments), WorldError);
  try {
    loadWorldYaml("/nonexistent/dir/w.yaml");
    FAIL() << "missing file loaded";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/w.yaml"), std::string::npos);
  }
}

TEST(WorldSpec, RejectsUnreadableMeshNamingTheFile) {
  try {
    loadMesh("/nonexistent/cave.obj");
    FAIL() << "missing mesh loaded";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cave.obj"), std::string::npos) << e.what();
  }
  const std::string junk = tempPath("world_spec_junk.stl");
  { std::ofstream(junk) << "this is not a mesh \x01\x02\x03"; }
  try {
    loadMesh(junk);
    FAIL() << "junk mesh loaded";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
  }
}
