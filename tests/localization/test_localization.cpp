#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/localization/marker_localizer.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "localization_eval.hpp"

using namespace ara;

namespace {
localization::MarkerMap map_of(const world::World& w) {
  localization::MarkerMap map;
  for (const auto& k : w.markers) map.markers.push_back({k.id, k.dictionary, k.size, world::marker_pose(w, k)});
  return map;
}
std::string error_of(const std::string& yaml) {
  try {
    localization::parse_marker_map(yaml, "map.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Localization, FromTheRobotsViewOfTheTwoSlabs) {
  const world::World w = world::load_world(std::string(ARA_SOURCE_DIR) + "/worlds/two_slabs.yaml");
  const world::RgbdCamera camera(w, world::CameraModel{});
  const Eigen::Isometry3d T_world_camera = w.view("robot_floor").T_world_camera;
  // The view's base: the robot at the origin facing +x; the mount is then T_base_camera.
  const Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d T_base_camera = T_world_base.inverse() * T_world_camera;
  const auto frame = camera.render(T_world_camera, 1);
  const auto loc = localization::localize(frame.rgb, camera.model().intrinsics, map_of(w), T_base_camera);
  ASSERT_EQ(loc.status, localization::LocalizationStatus::ok) << loc.reason;
  EXPECT_LT((loc.T_world_base.translation() - T_world_base.translation()).norm(), 0.005);
  EXPECT_LT(Eigen::AngleAxisd(loc.T_world_base.linear().transpose() * T_world_base.linear()).angle(), 1.0 * M_PI / 180);
  ASSERT_EQ(loc.markers.size(), 1u);
  EXPECT_TRUE(loc.markers[0].used);
  EXPECT_LT(loc.reprojection_px, 1.0);
  // A prior that says the standing surface faces the other way: the marker cannot be on it.
  Eigen::Isometry3d upside_down = T_base_camera;
  upside_down.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() * T_base_camera.linear();
  const auto wrong = localization::localize(frame.rgb, camera.model().intrinsics, map_of(w), upside_down);
  EXPECT_EQ(wrong.status, localization::LocalizationStatus::no_marker);
  EXPECT_NE(wrong.reason.find("normal"), std::string::npos) << wrong.reason;
}

TEST(Localization, NoMarkerGivesNoPose) {
  const world::World w = world::load_world(std::string(ARA_SOURCE_DIR) + "/worlds/two_slabs.yaml");
  const world::RgbdCamera camera(w, world::CameraModel{});
  // The wall view: no marker in sight.
  const auto frame = camera.render(w.view("robot_wall").T_world_camera, 1);
  const auto loc = localization::localize(frame.rgb, camera.model().intrinsics, map_of(w), w.view("robot_wall").T_world_camera);
  EXPECT_EQ(loc.status, localization::LocalizationStatus::no_marker);
  EXPECT_FALSE(loc.reason.empty());
  core::CameraIntrinsics small;
  small.width = 320, small.height = 240;
  EXPECT_THROW(localization::localize(frame.rgb, small, map_of(w), Eigen::Isometry3d::Identity()), core::InputError);
}

TEST(Localization, MeetsTheAccuracyGoalAndNeverReturnsACutOffMarker) {
  bench::LocalizationEvalOptions o;
  o.views = 150;
  o.seed = 7;
  const nlohmann::json r = bench::evaluate_localization(o);
  SCOPED_TRACE("seed 7: " + r.dump());
  const auto& at = r["at_0.5m"];
  ASSERT_GT(at["poses"].get<int>(), 5);
  EXPECT_LE(at["position_mm"]["p95"].get<double>(), 5.0);
  EXPECT_LE(at["yaw_deg"]["p95"].get<double>(), 1.0);
  EXPECT_EQ(r["cut_off"]["poses"].get<int>(), 0);
  EXPECT_GT(r["cut_off"]["views"].get<int>(), 20);
  // Occluded markers: either rejected, or a pose as good as the clean ones.
  if (r["occluded"]["poses"].get<int>() > 0) {
    EXPECT_LE(r["occluded"]["position_mm"]["max"].get<double>(), 30.0);
  }
}

TEST(Localization, MapFileErrorsNameTheKey) {
  const char* ok = "markers:\n  - {id: 3, dictionary: DICT_4X4_50, size: 0.08, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n";
  EXPECT_EQ(localization::parse_marker_map(ok, "map.yaml").markers.size(), 1u);
  EXPECT_NE(error_of("markers:\n  - {id: 3, dictionary: DICT_9X9, size: 0.08, pose: {xyz: [0, 0, 0]}}\n").find("unknown dictionary 'DICT_9X9'"),
            std::string::npos);
  EXPECT_NE(error_of("markers:\n  - {id: 3, size: -1, pose: {xyz: [0, 0, 0]}}\n").find("size must be > 0"), std::string::npos);
  EXPECT_NE(error_of(std::string(ok) + "  - {id: 3, size: 0.05, pose: {xyz: [1, 0, 0]}}\n").find("appears twice"), std::string::npos);
  EXPECT_NE(error_of("markers:\n  - {id: 3, size: 0.08, pose: {xyz: [0, 0, 0]}, colour: red}\n").find("unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(error_of("markers: []\n").find("no markers"), std::string::npos);
}
