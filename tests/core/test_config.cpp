#include <gtest/gtest.h>

#include "ara/core/camera.hpp"
#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
#include "ara/core/robot_facts.hpp"

using namespace ara::core;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Config, ReadsTypedValues) {
  const YamlMap root = YamlMap::parse("a: 1.5\nb: 3\nc: true\nd: hello\ne: [1, 2]\nf: {g: [1, 2, 3]}\n", "t.yaml");
  EXPECT_DOUBLE_EQ(root.get<double>("a"), 1.5);
  EXPECT_EQ(root.get<int>("b"), 3);
  EXPECT_TRUE(root.get<bool>("c"));
  EXPECT_EQ(root.get<std::string>("d"), "hello");
  EXPECT_TRUE(root.get<Eigen::Vector2d>("e").isApprox(Eigen::Vector2d(1, 2)));
  const YamlMap f = root.map("f");
  EXPECT_TRUE(f.get<Eigen::Vector3d>("g").isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(root.get_or<double>("missing", 9.0), 9.0);
  EXPECT_NO_THROW(f.finish());
  EXPECT_NO_THROW(root.finish());
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  const YamlMap root = YamlMap::parse("alpha: 1\nbetta: 2\n", "cfg.yaml");
  root.get<double>("alpha");
  root.get_or<double>("beta", 0.0);
  const std::string msg = error_of([&] { root.finish(); });
  EXPECT_NE(msg.find("cfg.yaml:2:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'betta'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("beta"), std::string::npos) << msg;  // the known keys are listed
}

TEST(Config, MissingRequiredKeyNamesThePath) {
  const YamlMap root = YamlMap::parse("outer:\n  x: 1\n", "cfg.yaml");
  const YamlMap outer = root.map("outer");
  const std::string msg = error_of([&] { outer.get<double>("y"); });
  EXPECT_NE(msg.find("cfg.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outer: missing required key 'y'"), std::string::npos) << msg;
}

TEST(Config, WrongTypesNameTheValue) {
  const YamlMap root = YamlMap::parse("n: abc\ni: 1.5\nb: maybe\nv: [1, 2, 3]\ns: [1]\nq: .nan\nu: -3\n", "w.yaml");
  std::string msg = error_of([&] { root.get<double>("n"); });
  EXPECT_NE(msg.find("w.yaml:1:4: n: expected a number, got 'abc'"), std::string::npos) << msg;
  msg = error_of([&] { root.get<int>("i"); });
  EXPECT_NE(msg.find("expected an integer, got '1.5'"), std::string::npos) << msg;
  msg = error_of([&] { root.get<bool>("b"); });
  EXPECT_NE(msg.find("expected true or false, got 'maybe'"), std::string::npos) << msg;
  msg = error_of([&] { root.get<Eigen::Vector2d>("v"); });
  EXPECT_NE(msg.find("expected a list of 2 numbers, got a list of 3 items"), std::string::npos) << msg;
  msg = error_of([&] { root.get<std::string>("s"); });
  EXPECT_NE(msg.find("expected a string"), std::string::npos) << msg;
  msg = error_of([&] { root.get<double>("q"); });
  EXPECT_NE(msg.find("expected a finite number"), std::string::npos) << msg;
  msg = error_of([&] { root.get<std::uint64_t>("u"); });
  EXPECT_NE(msg.find("expected a non-negative integer, got '-3'"), std::string::npos) << msg;
}

TEST(Config, MalformedAndMissingFiles) {
  std::string msg = error_of([] { YamlMap::parse("a: [1, 2\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
  msg = error_of([] { YamlMap::parse("- 1\n- 2\n", "list.yaml"); });
  EXPECT_NE(msg.find("top level must be a mapping"), std::string::npos) << msg;
  msg = error_of([] { YamlMap::parse("", "empty.yaml"); });
  EXPECT_NE(msg.find("empty.yaml: the top level must be a mapping, got null"), std::string::npos) << msg;
  msg = error_of([] { YamlMap::load_file("/nonexistent/x.yaml"); });
  EXPECT_NE(msg.find("/nonexistent/x.yaml: cannot open file"), std::string::npos) << msg;
}

TEST(Config, ListsOfMapsCarryTheirIndexInMessages) {
  const YamlMap root = YamlMap::parse("items:\n  - {a: 1}\n  - {a: x}\n", "l.yaml");
  const auto items = root.maps("items");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].get<double>("a"), 1.0);
  const std::string msg = error_of([&] { items[1].get<double>("a"); });
  EXPECT_NE(msg.find("items[1].a"), std::string::npos) << msg;
}

TEST(Parameters, CameraIntrinsicsValidateNamesTheField) {
  CameraIntrinsics k;
  EXPECT_NO_THROW(k.validate());
  k.fx = -1;
  const std::string msg = error_of([&] { k.validate(); });
  EXPECT_NE(msg.find("intrinsics.fx"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-1"), std::string::npos) << msg;
  k = CameraIntrinsics{};
  k.cy = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(k.validate(), ParameterError);
}

TEST(Parameters, PinholeRayAndProjectionAreInverse) {
  const CameraIntrinsics k;
  const Eigen::Vector3d p = 1.7 * k.ray(100.25, 400.5);
  const Eigen::Vector2d uv = k.project(p);
  EXPECT_NEAR(uv.x(), 100.25, 1e-9);
  EXPECT_NEAR(uv.y(), 400.5, 1e-9);
}

TEST(RobotFacts, ParsesEveryGroupAndNamesWhatIsWrong) {
  const std::string mount = "  camera_mount: {eye: [0.1, 0, 0.55], target: [0.8, 0, -0.15]}\n  foot_footprint: [0.28, 0.24]\n";
  const ara::core::RobotFacts f = ara::core::parse_robot_facts(
      "robot:\n" + mount + "  wheels: {radius: 0.03}\n  magnets: {force_contact_n: 150}\n  masses: {foot_kg: 2.0}\n", "r.yaml");
  EXPECT_DOUBLE_EQ(f.wheels.radius, 0.03);
  EXPECT_DOUBLE_EQ(f.magnet_force_n(0.0), 150.0);
  EXPECT_DOUBLE_EQ(f.magnet_force_n(1e-3), 150.0 / 4);
  EXPECT_DOUBLE_EQ(f.total_mass_kg(), 2 * 2.0 + 6 * 0.25 + 0.15);
  auto error = [&](const std::string& text) {
    try {
      ara::core::parse_robot_facts(text, "r.yaml");
    } catch (const ara::core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("robot:\n" + mount + "  wheels: {radius: -1}\n").find("robot.wheels.radius"), std::string::npos);
  EXPECT_NE(error("robot:\n" + mount + "  wheels: {spokes: 3}\n").find("spokes"), std::string::npos);
  EXPECT_NE(error("robot:\n" + mount + "  magnets: {length: 0.5}\n").find("must fit under robot.foot_body"), std::string::npos);
  EXPECT_NE(error("robot:\n  foot_footprint: [0.28, 0.24]\n").find("camera_mount"), std::string::npos);
  EXPECT_NE(error("robot:\n" + mount + "  masses: {foot_kg: .nan}\n").find("robot.masses.foot_kg"), std::string::npos);
}
