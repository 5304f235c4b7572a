#include <algorithm>
#include <iostream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/core/random.hpp"
#include "ara/localization/marker_localizer.hpp"
#include "ara/world/builders.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "localization_eval.hpp"

using namespace ara;

namespace {
localization::MarkerMap map_of(const world::World& w) {
  localization::MarkerMap map;
  for (const auto& k : w.markers) map.markers.push_back({k.id, k.dictionary, k.size, world::marker_pose(w, k)});
  return map;
}
// The InputError's message of parsing `text` with parse(text, source), or "no error".
template <class Parse>
std::string parse_error(Parse parse, const std::string& text, const char* source) {
  try {
    parse(text, source);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}
std::string error_of(const std::string& yaml) { return parse_error(localization::parse_marker_map, yaml, "map.yaml"); }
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
  EXPECT_EQ(wrong.status, localization::LocalizationStatus::no_usable_marker);
  EXPECT_FALSE(static_cast<bool>(wrong));
  EXPECT_NE(wrong.reason.find("normal"), std::string::npos) << wrong.reason;
}

namespace {
// The two slabs with a steel plate (an occluder) between the robot_floor camera and the marker,
// `along` of the way from the marker to the camera, facing the camera, `size` square, its centre
// shifted by `shift` (m, camera x and y) off the line of sight to the marker's centre.
world::World with_occluder(const world::World& w, double along, double size, const Eigen::Vector2d& shift) {
  const Eigen::Isometry3d T_world_camera = w.view("robot_floor").T_world_camera;
  const Eigen::Vector3d marker = world::marker_pose(w, w.markers[0]).translation();
  Eigen::Isometry3d pose = T_world_camera;
  pose.linear() = T_world_camera.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // z to the camera
  pose.translation() = marker + along * (T_world_camera.translation() - marker) + T_world_camera.linear().leftCols<2>() * shift;
  world::World out = w;
  out.members.push_back(world::plate("occluder", pose, size, size, 0.005));
  return out;
}

struct Coverage {
  int inside = 0, covered = 0;  // pixels whose line of sight meets the marker's black square; of those, hitting the occluder
  int border = 0, border_covered = 0;  // the same for the square's black border (its outer cell ring)
};
// From the geometry alone (pixel rays meeting the floor's plane z = 0) which pixels look at the
// marker, and from the rendered labels which of those see the occluder instead.
Coverage coverage(const world::World& w, const core::CameraIntrinsics& K, const Eigen::Isometry3d& T_world_camera,
                  const std::vector<std::uint16_t>& label, int occluder) {
  const Eigen::Isometry3d T_marker_world = world::marker_pose(w, w.markers[0]).inverse();
  const double half = w.markers[0].size / 2, cell = w.markers[0].size / 6, margin = 0.002;  // 4x4 bits + border: 6 cells
  Coverage c;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d d = T_world_camera.linear() * K.ray(u, v);
      if (d.z() >= 0) continue;
      const Eigen::Vector3d hit = T_world_camera.translation() - T_world_camera.translation().z() / d.z() * d;
      const double r = (T_marker_world * hit).head<2>().lpNorm<Eigen::Infinity>();
      if (r > half - margin) continue;
      const bool hidden = (label[static_cast<std::size_t>(v) * K.width + u] & ~world::kDefectBit) == occluder + 1;
      ++c.inside, c.covered += hidden;
      if (r > half - cell + margin) ++c.border, c.border_covered += hidden;
    }
  return c;
}
}  // namespace

// A marker really occluded: a steel plate in the scene between the camera and the marker (the
// labels show which of the marker's pixels it hides). Hidden entirely: no pose. Hidden in part:
// no pose, or one as good as the clean view's (the goal at this range: 5 mm, 1 deg).
TEST(Localization, AnOccludedMarkerGivesNoPoseOrAGoodOne) {
  const world::World clean = world::load_world(std::string(ARA_SOURCE_DIR) + "/worlds/two_slabs.yaml");
  const Eigen::Isometry3d T_world_camera = clean.view("robot_floor").T_world_camera;
  const Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  // the view's base (see above)
  const Eigen::Isometry3d T_base_camera = T_world_camera;
  const int floor = clean.member_index(clean.markers[0].member), occluder = static_cast<int>(clean.members.size());
  const double bound_m = 0.005, bound_deg = 1.0;
  auto error_of = [&](const localization::Localization& loc) {
    return std::pair{(loc.T_world_base.translation() - T_world_base.translation()).norm(),
                     Eigen::AngleAxisd(loc.T_world_base.linear().transpose() * T_world_base.linear()).angle() * 180 / M_PI};
  };
  {  // The same view without the plate: the marker is all there and gives a good pose.
    const world::RgbdCamera camera(clean, world::CameraModel{});
    const auto frame = camera.render(T_world_camera, 1);
    const Coverage c = coverage(clean, camera.model().intrinsics, T_world_camera, frame.label, floor);  // here "covered" = seen on the floor
    ASSERT_GT(c.inside, 1000);
    ASSERT_EQ(c.covered, c.inside);
    const auto loc = localization::localize(frame.rgb, camera.model().intrinsics, map_of(clean), T_base_camera);
    ASSERT_EQ(loc.status, localization::LocalizationStatus::ok) << loc.reason;
    EXPECT_LT(error_of(loc).first, bound_m);
    EXPECT_LT(error_of(loc).second, bound_deg);
  }
  struct Case {
    const char* name;
    double size;            // m, side of the plate
    Eigen::Vector2d shift;  // m
    double min_covered, max_covered;  // fraction of the marker's pixels the plate must hide
    bool border_intact;     // the plate hides none of the black border (only code bits)
  };
  // Half way to the camera, a shift s off the line of sight moves the plate's shadow 2 s at the marker
  // (measured perpendicular to the line of sight): a 0.15 m plate hides 0.3 m there, the 8 cm marker
  // (at most 0.07 m across that plane) entirely; shifted by half its side, its edge runs through the
  // marker's centre (half hidden), shifted so in x and y, a quadrant; a 16 mm plate hides +-16 mm
  // about the centre, at most +-20 mm on the floor seen 35 deg off its normal: code bits only, inside
  // the black border's inner edge at +-26.7 mm; a 4 mm plate shifted onto one of the 13.3 mm bit
  // cells hides part of that bit alone.
  const Case cases[] = {{"all", 0.15, {0, 0}, 1.0, 1.0, false},
                        {"half", 0.15, {0.075, 0}, 0.4, 0.6, false},
                        {"quadrant", 0.15, {0.075, 0.075}, 0.15, 0.35, false},
                        {"code bits", 0.016, {0, 0}, 0.1, 0.4, true},
                        {"one bit", 0.004, {-0.0033, -0.0025}, 0.01, 0.028, true}};  // at most 1/36 of the square
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    const world::World w = with_occluder(clean, 0.5, k.size, k.shift);
    const world::RgbdCamera camera(w, world::CameraModel{});
    const auto frame = camera.render(T_world_camera, 1);
    const Coverage c = coverage(w, camera.model().intrinsics, T_world_camera, frame.label, occluder);
    ASSERT_GT(c.inside, 1000);
    const double covered = static_cast<double>(c.covered) / c.inside;
    ASSERT_GE(covered, k.min_covered);
    ASSERT_LE(covered, k.max_covered);
    if (k.border_intact) {
      ASSERT_GT(c.border, 300);
      ASSERT_EQ(c.border_covered, 0);
    }
    const auto loc = localization::localize(frame.rgb, camera.model().intrinsics, map_of(w), T_base_camera);
    std::cout << k.name << ": " << 100 * covered << " % of the marker hidden: " << localization::to_string(loc.status) << " "
              << (loc.status == localization::LocalizationStatus::ok ? std::to_string(1000 * error_of(loc).first) + " mm off" : loc.reason) << "\n";
    if (k.min_covered == 1.0) {
      EXPECT_NE(loc.status, localization::LocalizationStatus::ok);
      EXPECT_EQ(std::count_if(loc.markers.begin(), loc.markers.end(), [](const auto& m) { return m.used; }), 0);
    } else if (loc.status == localization::LocalizationStatus::ok) {
      EXPECT_LT(error_of(loc).first, bound_m);
      EXPECT_LT(error_of(loc).second, bound_deg);
    } else {
      EXPECT_FALSE(loc.reason.empty());
    }
  }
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
  // Markers partly under a painted bar: either rejected, or a pose no worse than the clean ones
  // over the same distances (p95 up to 22 mm beyond 0.85 m, docs/localization.md); "max" is -1
  // when there are none.
  EXPECT_GT(r["occluded"]["views"].get<int>(), 20);
  EXPECT_LE(r["occluded"]["position_mm"]["max"].get<double>(), 30.0);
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

// ---- calibration files with distortion ----

namespace {
// camera_calibration_parsers' format, as `cameracalibrator.py` writes it (a Kinect-like camera).
const char* kRosCameraInfo = R"(image_width: 640
image_height: 480
camera_name: rgb_A00362A07957104A
camera_matrix:
  rows: 3
  cols: 3
  data: [525.0, 0.0, 319.5, 0.0, 521.5, 239.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.2624, -0.9531, -0.0054, 0.0026, 1.1633]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [525.0, 0.0, 319.5, 0.0, 0.0, 521.5, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
)";
// cv::FileStorage's YAML, as OpenCV's calibration sample writes it.
const char* kOpenCvCalibration = R"(%YAML:1.0
---
calibration_time: "Thu 17 Dec 2026 20:00:00 UTC"
image_width: 1280
image_height: 720
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.1556072719327040e+02, 0., 6.4065317687466430e+02, 0.,
       9.1410197335938830e+02, 3.5859637765120913e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 9.7432771873558340e-02, -1.9966617542221210e-01,
       -2.7862006592016430e-04, 6.5240931129403250e-04,
       4.2734313012286020e-02 ]
avg_reprojection_error: 2.1893453374521910e-01
)";
std::string calibration_error(const std::string& text) { return parse_error(localization::parse_camera_calibration, text, "cam.yaml"); }
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}
}  // namespace

TEST(CameraCalibration, ReadsRosCameraInfoAndOpenCvFiles) {
  const localization::CameraCalibration ros = localization::parse_camera_calibration(kRosCameraInfo, "rgb.yaml");
  EXPECT_EQ(ros.intrinsics.width, 640);
  EXPECT_EQ(ros.intrinsics.height, 480);
  EXPECT_DOUBLE_EQ(ros.intrinsics.fx, 525.0);
  EXPECT_DOUBLE_EQ(ros.intrinsics.fy, 521.5);
  EXPECT_DOUBLE_EQ(ros.intrinsics.cx, 319.5);
  EXPECT_DOUBLE_EQ(ros.intrinsics.cy, 239.5);
  EXPECT_EQ(ros.model, "plumb_bob");
  EXPECT_EQ(ros.distortion, (std::vector<double>{0.2624, -0.9531, -0.0054, 0.0026, 1.1633}));
  const localization::CameraCalibration cv = localization::parse_camera_calibration(kOpenCvCalibration, "out_camera_data.yml");
  EXPECT_EQ(cv.intrinsics.width, 1280);
  EXPECT_EQ(cv.intrinsics.height, 720);
  EXPECT_NEAR(cv.intrinsics.fx, 915.56072719327040, 1e-9);
  EXPECT_NEAR(cv.intrinsics.cy, 358.59637765120913, 1e-9);
  ASSERT_EQ(cv.distortion.size(), 5u);
  EXPECT_NEAR(cv.distortion[4], 0.042734313012286020, 1e-12);
  // All-zero coefficients are no distortion.
  const std::string zero = replaced(kRosCameraInfo, "[0.2624, -0.9531, -0.0054, 0.0026, 1.1633]", "[0, 0, 0, 0, 0]");
  EXPECT_TRUE(localization::parse_camera_calibration(zero, "z.yaml").distortion.empty());
}

TEST(CameraCalibration, ErrorsNameTheKey) {
  EXPECT_NE(calibration_error(replaced(kRosCameraInfo, "camera_matrix:", "cam_matrix:")).find("camera_matrix"), std::string::npos);
  EXPECT_NE(calibration_error(replaced(kRosCameraInfo, "image_width: 640\n", "")).find("image_width"), std::string::npos);
  EXPECT_NE(calibration_error(replaced(kRosCameraInfo, "plumb_bob", "equidistant")).find("equidistant"), std::string::npos);
  EXPECT_NE(calibration_error(replaced(kRosCameraInfo, "cols: 5", "cols: 4")).find("5 numbers for a 1 x 4"), std::string::npos);
  EXPECT_NE(calibration_error(replaced(kRosCameraInfo, "[525.0, 0.0, 319.5", "[525.0, 2.0, 319.5")).find("no skew"), std::string::npos);
  EXPECT_NE(calibration_error(replaced(kRosCameraInfo, "0.2624", ".nan")).find("finite"), std::string::npos);
  EXPECT_NE(calibration_error(replaced(kRosCameraInfo, "525.0, 0.0, 319.5", "-525.0, 0.0, 319.5")).find("fx"), std::string::npos);
  EXPECT_NE(calibration_error("image_width: [").find("cam.yaml"), std::string::npos);
}

// The robot_floor view through a lens with strong barrel distortion (k1 -0.3, the image's corners
// move by about 40 px): the rendered ideal image resampled where the lens would put each pixel.
// With the calibration's coefficients the base is found within the accuracy goal (5 mm, 1 deg);
// the same image read as an ideal pinhole's is farther off (the test's distortion matters).
TEST(Localization, ThroughALensDistortion) {
  const world::World w = world::load_world(std::string(ARA_SOURCE_DIR) + "/worlds/two_slabs.yaml");
  const world::RgbdCamera camera(w, world::CameraModel{});
  const Eigen::Isometry3d T_world_camera = w.view("robot_floor").T_world_camera;
  const Eigen::Isometry3d T_base_camera = T_world_camera;  // the base at the world's origin
  const auto frame = camera.render(T_world_camera, 1);
  localization::CameraCalibration lens;
  lens.intrinsics = camera.model().intrinsics;
  lens.distortion = {-0.30, 0.12, 0.0015, -0.001, -0.02};
  const core::CameraIntrinsics& K = lens.intrinsics;
  const cv::Matx33d Km(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  std::vector<cv::Point2f> raw, ideal;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) raw.emplace_back(static_cast<float>(u), static_cast<float>(v));
  cv::undistortPoints(raw, ideal, Km, lens.distortion, cv::noArray(), Km);
  cv::Mat map_x(K.height, K.width, CV_32F), map_y(K.height, K.width, CV_32F);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) map_x.at<float>(v, u) = ideal[v * K.width + u].x, map_y.at<float>(v, u) = ideal[v * K.width + u].y;
  core::RgbImage distorted = frame.rgb;
  const cv::Mat src(K.height, K.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data.data()));
  cv::Mat dst(K.height, K.width, CV_8UC3, distorted.data.data());
  cv::remap(src, dst, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128, 128, 128));
  auto errors = [&](const localization::Localization& loc) {
    return std::pair{1e3 * loc.T_world_base.translation().norm(), Eigen::AngleAxisd(loc.T_world_base.linear()).angle() * 180 / M_PI};
  };
  const auto with = localization::localize(distorted, lens, map_of(w), T_base_camera);
  ASSERT_EQ(with.status, localization::LocalizationStatus::ok) << with.reason;
  const auto [mm, deg] = errors(with);
  EXPECT_LT(mm, 5.0);
  EXPECT_LT(deg, 1.0);
  EXPECT_LT(with.reprojection_px, 1.0);
  const auto without = localization::localize(distorted, K, map_of(w), T_base_camera);
  if (without.status == localization::LocalizationStatus::ok) {
    EXPECT_GT(errors(without).first, 2 * mm) << mm;
  }
  std::cout << "through the lens: " << mm << " mm, " << deg << " deg; read as a pinhole: "
            << (without ? std::to_string(errors(without).first) + " mm" : std::string(localization::to_string(without.status))) << "\n";
}

// ---- printed markers: the black square in a white quiet zone, on dark steel ----

namespace {
// A camera image of marker 7 of DICT_4X4_50 (side 0.08 m) printed with a white margin of
// `margin` m all round and taped to dark steel (grey 60), seen by the default intrinsics from
// T_camera_marker: every pixel's ray meets the marker's plane, 3 x 3 samples per pixel (as the
// sensor integrates its area), with the sensor's noise (sigma 2 grey levels).
core::RgbImage printed_marker_view(const Eigen::Isometry3d& T_camera_marker, double margin, std::uint64_t seed) {
  const core::CameraIntrinsics K{};
  const double side = 0.08;
  cv::Mat code;
  cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), 7, 600, code, 1);
  const Eigen::Isometry3d T_marker_camera = T_camera_marker.inverse();
  const Eigen::Vector3d o = T_marker_camera.translation();
  core::RgbImage img;
  img.width = K.width, img.height = K.height;
  img.data.assign(static_cast<std::size_t>(3 * K.width * K.height), 0);
  core::SplitMix64 rng{seed};
  auto noise = [&] {  // about N(0, 2): the sum of four uniform draws
    double sum = 0;
    for (int k = 0; k < 4; ++k) sum += rng.uniform() - 0.5;
    return 2.0 * std::sqrt(3.0) * sum;
  };
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      double grey = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const Eigen::Vector3d ray = T_marker_camera.linear() * K.ray(u - 1.0 / 3 + a / 3.0, v - 1.0 / 3 + b / 3.0);
          double g = 60;
          if (ray.z() * o.z() < 0) {
            const Eigen::Vector3d p = o - o.z() / ray.z() * ray;  // on the marker's plane, marker frame (y up)
            if (std::abs(p.x()) < side / 2 && std::abs(p.y()) < side / 2) {
              const int cu = std::clamp(static_cast<int>((p.x() / side + 0.5) * code.cols), 0, code.cols - 1);
              const int cv_ = std::clamp(static_cast<int>((0.5 - p.y() / side) * code.rows), 0, code.rows - 1);
              g = code.at<std::uint8_t>(cv_, cu) ? 235 : 25;
            } else if (std::abs(p.x()) < side / 2 + margin && std::abs(p.y()) < side / 2 + margin) {
              g = 235;
            }
          }
          grey += g / 9;
        }
      const auto q = static_cast<std::uint8_t>(std::clamp(grey + noise(), 0.0, 255.0));
      for (int c = 0; c < 3; ++c) img.data[3 * (v * K.width + u) + c] = q;
    }
  return img;
}
}  // namespace

// At least 99 % of printed markers fully in view localised within 5 mm / 1 deg at 0.5 m, for views
// from 0.3 to 0.8 m and 0 to 60 deg off the marker's normal, with quiet zones of one module (13 mm)
// and of 5 mm (a tight crop). The same views through OpenCV's default detector settings and the
// free 6-DoF pose are printed beside ours (docs/localization.md has both).
namespace {
struct PrintedSweep {
  int views = 0, found = 0, within = 0, views_05 = 0, within_05 = 0;
  std::string misses;
};
PrintedSweep printed_sweep(const localization::LocalizerParams& params) {
  const core::CameraIntrinsics K{};
  localization::MarkerMap map;
  map.markers.push_back({7, "DICT_4X4_50", 0.08, Eigen::Isometry3d::Identity()});
  PrintedSweep r;
  std::uint64_t seed = 0;
  for (double margin : {0.0133, 0.005})
    for (double d : {0.3, 0.4, 0.5, 0.6, 0.8})
      for (double tilt_deg : {0.0, 15.0, 30.0, 45.0, 60.0})
        for (int k = 0; k < 4; ++k) {
          const double tilt = tilt_deg * M_PI / 180, az = k * M_PI / 2 + 0.3;
          // The camera on a sphere of radius d about the marker, looking at its centre, the image's
          // x axis level (perpendicular to the marker's normal z).
          const Eigen::Vector3d eye = d * Eigen::Vector3d(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt));
          const Eigen::Vector3d z = -eye.normalized();
          Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
          if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
          x.normalize();
          Eigen::Isometry3d T_marker_camera = Eigen::Isometry3d::Identity();
          T_marker_camera.linear() << x, z.cross(x), z;
          T_marker_camera.translation() = eye;
          // The base stands on the marker's plane at its centre (base = marker = world frame).
          const core::RgbImage img = printed_marker_view(T_marker_camera.inverse(), margin, ++seed);
          const auto loc = localization::localize(img, K, map, T_marker_camera, params);
          ++r.views;
          r.found += !loc.markers.empty();
          const bool ok = loc && loc.T_world_base.translation().norm() < 0.005 && Eigen::AngleAxisd(loc.T_world_base.linear()).angle() < M_PI / 180;
          r.within += ok;
          if (d == 0.5) r.views_05 += 1, r.within_05 += ok;
          if (!ok)
            r.misses += fmt::format(" [{:.1f} m {:.0f} deg az {} margin {:.0f} mm: {}]", d, tilt_deg, k, margin * 1e3,
                                    loc ? fmt::format("{:.1f} mm {:.2f} deg", 1e3 * loc.T_world_base.translation().norm(),
                                                      Eigen::AngleAxisd(loc.T_world_base.linear()).angle() * 180 / M_PI)
                                        : loc.reason);
        }
  return r;
}
}  // namespace

TEST(Localization, PrintedMarkersWithAQuietZoneAtObliqueViews) {
  const PrintedSweep ours = printed_sweep({});
  localization::LocalizerParams opencv;  // OpenCV's detector defaults, the free pose
  opencv.min_marker_distance_rate = 0.05;
  opencv.corner_window_px = 5;
  opencv.on_marker_surface = false;
  const PrintedSweep theirs = printed_sweep(opencv);
  for (const auto* r : {&ours, &theirs})
    std::cout << (r == &ours ? "ours" : "OpenCV's defaults, free pose") << ": detected " << r->found << "/" << r->views
              << ", within 5 mm / 1 deg " << r->within << "/" << r->views << " (at 0.5 m " << r->within_05 << "/" << r->views_05 << ")"
              << (r == &ours ? r->misses : "") << "\n";
  EXPECT_GE(ours.within_05, ours.views_05 * 99 / 100);
  EXPECT_GE(ours.found, ours.views * 99 / 100);
  EXPECT_GE(ours.within, ours.views * 95 / 100);
}
