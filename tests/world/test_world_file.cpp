#include <functional>

#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/world/world.hpp"

using namespace ara;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    world::parse_world(yaml, "test.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

const char* kPlate = R"(
members:
  - name: deck
    pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
    outline: [[-0.5, -0.5], [1.0, -0.5], [1.0, 0.5], [-0.5, 0.5]]
    holes: [[[0.2, 0.1], [0.3, 0.1], [0.3, 0.2], [0.2, 0.2]]]
    thickness: 0.01
    corrosion: {seed: 7, coverage: 0.2}
markers:
  - {id: 3, dictionary: DICT_4X4_50, member: deck, xy: [0.1, -0.2], size: 0.08, yaw: 0.0}
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kPlate;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}
}  // namespace

TEST(WorldFile, ParsesTheIssueExample) {
  const world::World w = world::parse_world(kPlate, "test.yaml");
  ASSERT_EQ(w.members.size(), 1u);
  const world::Member& m = w.members[0];
  EXPECT_EQ(m.name, "deck");
  EXPECT_EQ(m.face.outline.size(), 4u);
  EXPECT_EQ(m.face.holes.size(), 1u);
  EXPECT_DOUBLE_EQ(m.thickness, 0.01);
  ASSERT_TRUE(m.corrosion);
  EXPECT_EQ(m.corrosion->seed, 7u);
  ASSERT_EQ(w.markers.size(), 1u);
  EXPECT_EQ(w.markers[0].member, "deck");
  EXPECT_TRUE(world::on_top_face(m, {0.0, 0.0, 0.0}));
  EXPECT_FALSE(world::on_top_face(m, {0.25, 0.15, 0.0}));  // in the hole
  EXPECT_FALSE(world::on_top_face(m, {0.0, 0.0, 0.01}));   // above the face
}

TEST(WorldFile, RpyIsFixedAxisXYZInRadians) {
  const world::World w =
      world::parse_world(with("rpy: [0, 0, 0]", "rpy: [0, 0, 1.5707963267948966]"), "test.yaml");
  // Yaw 90 deg: the member's x axis points along world y.
  EXPECT_NEAR((w.members[0].pose.linear().col(0) - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
}

TEST(WorldFile, EmbeddedWorldsLoad) {
  const world::World slabs = world::load_world(std::string(ARA_SOURCE_DIR) + "/worlds/two_slabs.yaml");
  EXPECT_EQ(slabs.members.size(), 2u);
  EXPECT_GE(slabs.views.size(), 2u);
  // The wall faces the robot: its outward normal is -x.
  const int wall = slabs.member_index("wall_slab");
  ASSERT_GE(wall, 0);
  EXPECT_NEAR((slabs.members[wall].pose.linear().col(2) + Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  const world::World girder = world::load_world(std::string(ARA_SOURCE_DIR) + "/worlds/girder.yaml");
  const int lower = girder.member_index("lower_plate");
  const int deck = girder.member_index("girder/top_flange");
  ASSERT_GE(lower, 0);
  ASSERT_GE(deck, 0);
  EXPECT_NEAR(girder.members[deck].pose.translation().z() - girder.members[lower].pose.translation().z(), 0.07, 1e-12);
  EXPECT_EQ(girder.members[lower].face.holes.size(), 6u);
}

TEST(WorldFile, BadWorldsNameTheMember) {
  // Self-intersecting outline (a bow tie).
  std::string msg = error_of(with("[[-0.5, -0.5], [1.0, -0.5], [1.0, 0.5], [-0.5, 0.5]]",
                                  "[[-0.5, -0.5], [1.0, 0.5], [1.0, -0.5], [-0.5, 0.5]]"));
  EXPECT_NE(msg.find("member 'deck'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outline is not simple"), std::string::npos) << msg;
  // Hole outside its outline.
  msg = error_of(with("[[0.2, 0.1], [0.3, 0.1], [0.3, 0.2], [0.2, 0.2]]", "[[2.2, 0.1], [2.3, 0.1], [2.3, 0.2], [2.2, 0.2]]"));
  EXPECT_NE(msg.find("member 'deck'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hole 0 is not inside the outline"), std::string::npos) << msg;
  // Duplicate names.
  const std::string doubled = std::string(kPlate).replace(std::string(kPlate).find("markers:"), 8,
      "  - name: deck\n    pose: {xyz: [0, 0, 1]}\n    outline: [[0, 0], [1, 0], [1, 1]]\n    thickness: 0.01\nmarkers:");
  msg = error_of(doubled);
  EXPECT_NE(msg.find("member 'deck': duplicate name"), std::string::npos) << msg;
  // Unknown marker dictionary, id outside it, unknown member, decal over a hole or off the face.
  msg = error_of(with("DICT_4X4_50", "DICT_9X9_1"));
  EXPECT_NE(msg.find("unknown dictionary 'DICT_9X9_1'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("member 'deck'"), std::string::npos) << msg;
  msg = error_of(with("id: 3,", "id: 50,"));
  EXPECT_NE(msg.find("id outside DICT_4X4_50"), std::string::npos) << msg;
  msg = error_of(with("member: deck,", "member: dek,"));
  EXPECT_NE(msg.find("member 'dek': no such member"), std::string::npos) << msg;
  msg = error_of(with("xy: [0.1, -0.2]", "xy: [0.25, 0.15]"));
  EXPECT_NE(msg.find("covers a hole"), std::string::npos) << msg;
  msg = error_of(with("xy: [0.1, -0.2]", "xy: [0.98, 0.0]"));
  EXPECT_NE(msg.find("not fully on the member's face"), std::string::npos) << msg;
  // Thickness and corrosion values.
  msg = error_of(with("thickness: 0.01", "thickness: -0.01"));
  EXPECT_NE(msg.find("member 'deck': thickness must be > 0"), std::string::npos) << msg;
  msg = error_of(with("coverage: 0.2", "coverage: 1.2"));
  EXPECT_NE(msg.find("member 'deck': corrosion coverage must be in [0, 1], got 1.2"), std::string::npos) << msg;
}

TEST(WorldFile, SchemaErrorsNameFileLineAndKey) {
  std::string msg = error_of(with("thickness: 0.01", "thicknes: 0.01"));
  EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("members[0]: missing required key 'thickness'"), std::string::npos) << msg;
  msg = error_of(with("    thickness: 0.01", "    thickness: 0.01\n    colour: red"));
  EXPECT_NE(msg.find("test.yaml:8:5: members[0]: unknown key 'colour'"), std::string::npos) << msg;
  msg = error_of(with("thickness: 0.01", "thickness: thin"));
  EXPECT_NE(msg.find("members[0].thickness: expected a number, got 'thin'"), std::string::npos) << msg;
  msg = error_of(with("xyz: [0, 0, 0]", "xyz: [0, 0]"));
  EXPECT_NE(msg.find("members[0].pose.xyz: expected a list of 3 numbers"), std::string::npos) << msg;
  msg = error_of(with("[1.0, 0.5],", "[1.0],"));
  EXPECT_NE(msg.find("members[0].outline[2]: expected an [x, y] pair"), std::string::npos) << msg;
  msg = error_of("members: []\n");
  EXPECT_NE(msg.find("no members"), std::string::npos) << msg;
  msg = error_of("shapes:\n  - {type: box, name: b, pose: {xyz: [0, 0, 0]}}\n");
  EXPECT_NE(msg.find("unknown shape type 'box'"), std::string::npos) << msg;
  msg = error_of("garbage: [\n");
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
  EXPECT_THROW(world::load_world("/nonexistent/world.yaml"), core::InputError);
}

TEST(WorldFile, ViewsAreLookedUpByName) {
  const world::World w = world::load_world(std::string(ARA_SOURCE_DIR) + "/worlds/two_slabs.yaml");
  const world::View& v = w.view("robot_floor");
  // The camera looks ahead (+x) and down.
  EXPECT_GT(v.T_world_camera.linear().col(2).x(), 0.0);
  EXPECT_LT(v.T_world_camera.linear().col(2).z(), 0.0);
  try {
    w.view("nope");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_floor"), std::string::npos) << e.what();
  }
}
