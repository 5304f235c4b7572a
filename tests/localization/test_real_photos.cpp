// ArUco localization on real photographs (tests/data/real_photos, OpenCV's own tutorial photos,
// Apache-2.0): printed markers seen by a real webcam, with its real calibration file.
//
// There is no ground truth by construction of the scene, but there is one of the print: the ChArUco
// board's layout (5 x 7 squares of 4 cm, 2 cm markers of DICT_6X6_250, ids 0-16) is known, and its
// chessboard corners (24 saddle points, interpolated from the markers and refined by OpenCV) give the
// camera's pose independently of the marker corners that localization uses. That pose is the
// reference: ours must agree with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include <fmt/format.h>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "ara/core/image.hpp"
#include "ara/localization/camera_calibration.hpp"
#include "ara/localization/marker_localizer.hpp"

using namespace ara;

namespace {

const std::string kDir = std::string(ARA_SOURCE_DIR) + "/tests/data/real_photos/";

cv::Mat to_gray(const core::RgbImage& img) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.data.data()));
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  return gray;
}

// The board's surface frame S: OpenCV's ChArUco board frame (x right, y down the print, z into the
// paper) turned half round about x, so that z points out of the printed face as a marker's does.
Eigen::Vector3d on_surface(const cv::Point3f& p) { return {p.x, -p.y, -p.z}; }

struct Board {
  cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250);
  cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(5, 7, 0.04f, 0.02f, dictionary);

  // The map of the 17 markers as printed, in S: each marker's frame from its corners.
  localization::MarkerMap map() const {
    localization::MarkerMap m;
    for (std::size_t k = 0; k < board->ids.size(); ++k) {
      const auto& c = board->objPoints[k];  // top-left, top-right, bottom-right, bottom-left
      const Eigen::Vector3d tl = on_surface(c[0]), tr = on_surface(c[1]), br = on_surface(c[2]), bl = on_surface(c[3]);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      const Eigen::Vector3d x = (tr - tl).normalized(), y = (tl - bl).normalized();
      T.linear() << x, y, x.cross(y);
      T.translation() = (tl + tr + br + bl) / 4;
      m.markers.push_back({board->ids[k], "DICT_6X6_250", (tr - tl).norm(), T});
    }
    return m;
  }

  // The reference: the camera's pose in S from the ChArUco corners (OpenCV's detector defaults,
  // OpenCV's interpolation and board pose), or nullopt.
  std::optional<Eigen::Isometry3d> reference(const cv::Mat& gray, const localization::CameraCalibration& cal, int* corners) const {
    std::vector<int> ids;
    std::vector<std::vector<cv::Point2f>> found;
    cv::aruco::detectMarkers(gray, dictionary, found, ids);
    const cv::Matx33d K(cal.intrinsics.fx, 0, cal.intrinsics.cx, 0, cal.intrinsics.fy, cal.intrinsics.cy, 0, 0, 1);
    const cv::Mat D(cal.distortion, true);
    cv::Mat cc, cid, rvec, tvec;
    *corners = ids.empty() ? 0 : cv::aruco::interpolateCornersCharuco(found, ids, gray, board, cc, cid, K, D);
    if (*corners < 12 || !cv::aruco::estimatePoseCharucoBoard(cc, cid, board, K, D, rvec, tvec)) return std::nullopt;
    const Eigen::Vector3d r(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
    const Eigen::Isometry3d T_camera_board = Eigen::Translation3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)) *
                                             Eigen::AngleAxisd(r.norm(), r.normalized());
    Eigen::Isometry3d T_board_surface = Eigen::Isometry3d::Identity();
    T_board_surface.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
    return T_board_surface.inverse() * T_camera_board.inverse();
  }
};

double deg(double rad) { return rad * 180.0 / M_PI; }

struct PoseError {
  double mm = 0, deg = 0;
};
PoseError error_of(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d d = truth.inverse() * estimate;
  return {1e3 * (estimate.translation() - truth.translation()).norm(), deg(Eigen::AngleAxisd(d.linear()).angle())};
}

const std::vector<std::string> kBoardPhotos = {"charuco_img_00.jpg", "charuco_img_01.jpg", "charuco_img_02.jpg", "charuco_img_03.jpg",
                                               "charuco_occluded.jpg"};

}  // namespace

// The calibration file that came with the photos (OpenCV's calibration sample's output, with its
// extra keys) reads exactly.
TEST(RealPhotos, TheCameraCalibrationFileReads) {
  const auto cal = localization::load_camera_calibration(kDir + "camera_charuco.yml");
  EXPECT_EQ(cal.intrinsics.width, 640);
  EXPECT_EQ(cal.intrinsics.height, 480);
  EXPECT_DOUBLE_EQ(cal.intrinsics.fx, 4.5251072219637672e+02);
  EXPECT_DOUBLE_EQ(cal.intrinsics.fy, 4.5676707935146891e+02);
  EXPECT_DOUBLE_EQ(cal.intrinsics.cx, 3.1770297317353277e+02);
  EXPECT_DOUBLE_EQ(cal.intrinsics.cy, 2.7775155919135995e+02);
  ASSERT_EQ(cal.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(cal.distortion[1], -1.0854664722560681e+00);
  EXPECT_DOUBLE_EQ(cal.distortion[4], 2.9542589406810080e+00);
}

// Every marker a person sees on the ChArUco board is found (17 on the four photos; 13 where a mouse
// lies on the board), and the camera's pose from the markers agrees with the pose from the board's
// chessboard corners: within 2 mm and 0.3 deg from all markers (the free pose, every degree of
// freedom from the markers; and, as on the robot, the base put on the markers' surface with the
// extrinsics known), within 8 mm and 3 deg from any one 2 cm marker (16-33 px) alone on the
// surface. A single marker's free pose is printed, not judged: so small a square fixes its own tilt
// to degrees. OpenCV's default detector settings are run beside ours on the same photos.
TEST(RealPhotos, TheChArUcoBoardsMarkersAreFoundAndAgreeWithItsCorners) {
  const Board board;
  const localization::MarkerMap map = board.map();
  const auto cal = localization::load_camera_calibration(kDir + "camera_charuco.yml");
  localization::LocalizerParams ours;
  localization::LocalizerParams free_pose;
  free_pose.on_marker_surface = false;
  localization::LocalizerParams opencv;  // OpenCV's detector defaults, the free pose
  opencv.min_marker_distance_rate = 0.05;
  opencv.corner_window_px = 5;
  opencv.on_marker_surface = false;
  const std::map<std::string, std::set<int>> hidden = {{"charuco_occluded.jpg", {11, 13, 14, 16}}};  // under the mouse

  std::vector<double> single_mm, single_deg, free_mm, free_deg;
  for (const std::string& name : kBoardPhotos) {
    SCOPED_TRACE(name);
    const core::RgbImage img = core::read_rgb(kDir + name);
    int corners = 0;
    const auto T_surface_camera = board.reference(to_gray(img), cal, &corners);
    ASSERT_TRUE(T_surface_camera) << "no ChArUco reference (" << corners << " corners)";
    // The base stands on the board's surface at its origin: the extrinsics are the reference's.
    const Eigen::Isometry3d& T_base_camera = *T_surface_camera;
    std::set<int> in_view;
    for (int id = 0; id < 17; ++id)
      if (!hidden.contains(name) || !hidden.at(name).contains(id)) in_view.insert(id);

    std::string line = fmt::format("{}: {} ChArUco corners, the camera {:.2f} m from the board's origin, its axis {:.0f} deg off the normal;",
                                   name, corners, T_surface_camera->translation().norm(),
                                   deg(std::acos(std::abs(T_surface_camera->linear()(2, 2)))));
    for (const auto* params : {&ours, &free_pose, &opencv}) {
      const auto loc = localization::localize(img, cal, map, T_base_camera, *params);
      std::set<int> found;
      int used = 0;
      for (const auto& m : loc.markers) found.insert(m.id), used += m.used;
      const PoseError e = loc ? error_of(loc.T_world_base, Eigen::Isometry3d::Identity()) : PoseError{1e9, 1e9};
      line += fmt::format(" {}: {} found, {} used, {:.2f} mm / {:.3f} deg;",
                          params == &ours ? "ours" : params == &free_pose ? "ours, free pose" : "OpenCV's defaults", found.size(), used, e.mm, e.deg);
      if (params == &opencv) {
        for (const auto& m : loc.markers)
          if (!m.used) line += fmt::format(" [{}: {}]", m.id, m.rejected);
        continue;
      }
      EXPECT_EQ(found, in_view);
      EXPECT_EQ(used, static_cast<int>(in_view.size()));
      for (const auto& m : loc.markers) EXPECT_EQ(std::count_if(loc.markers.begin(), loc.markers.end(), [&](const auto& o) { return o.id == m.id; }), 1);
      ASSERT_TRUE(loc) << loc.reason;
      EXPECT_LT(e.mm, 2.0);
      EXPECT_LT(e.deg, 0.3);
    }
    // Each marker alone: on the surface (judged), and its free pose (printed).
    for (int id : in_view) {
      localization::MarkerMap one;
      one.markers.push_back(*map.find("DICT_6X6_250", id));
      const auto loc = localization::localize(img, cal, one, T_base_camera, ours);
      ASSERT_TRUE(loc) << "marker " << id << ": " << loc.reason;
      const PoseError e = error_of(loc.T_world_base, Eigen::Isometry3d::Identity());
      single_mm.push_back(e.mm), single_deg.push_back(e.deg);
      const auto free = localization::localize(img, cal, one, T_base_camera, free_pose);
      if (free) {
        const PoseError f = error_of(free.T_world_base, Eigen::Isometry3d::Identity());
        free_mm.push_back(f.mm), free_deg.push_back(f.deg);
      }
      EXPECT_LT(e.mm, 8.0) << "marker " << id;
      EXPECT_LT(e.deg, 3.0) << "marker " << id;
    }
    std::cout << line << "\n";
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  std::cout << "one marker alone (" << single_mm.size() << "): median " << median(single_mm) << " mm / " << median(single_deg)
            << " deg, max " << *std::max_element(single_mm.begin(), single_mm.end()) << " mm / "
            << *std::max_element(single_deg.begin(), single_deg.end()) << " deg; the free pose (" << free_mm.size() << "): median "
            << median(free_mm) << " mm / " << median(free_deg) << " deg, max " << *std::max_element(free_mm.begin(), free_mm.end())
            << " mm / " << *std::max_element(free_deg.begin(), free_deg.end()) << " deg\n";
}

// A photograph of six markers on a sheet (another camera, no calibration shipped: only detection is
// judged). Each marker is one observation: with minMarkerDistanceRate 0.01 OpenCV returns markers
// 40 and 98 twice each, their outlines found at two threshold windows; they must not count twice.
TEST(RealPhotos, EachPrintedMarkerIsOneObservation) {
  const core::RgbImage img = core::read_rgb(kDir + "single_markers.jpg");
  localization::CameraCalibration cal;
  cal.intrinsics = core::CameraIntrinsics{640, 480, 600, 600, 319.5, 239.5};
  localization::MarkerMap map;
  for (int id : {23, 40, 62, 98, 124, 203}) map.markers.push_back({id, "DICT_6X6_250", 0.05, Eigen::Isometry3d::Identity()});
  const auto loc = localization::localize(img, cal, map, Eigen::Isometry3d::Identity(), {});
  std::multiset<int> ids;
  for (const auto& m : loc.markers) ids.insert(m.id);
  EXPECT_EQ(ids, (std::multiset<int>{23, 40, 62, 98, 124, 203}));
}
