#pragma once
// Robot localization from ArUco markers on the steel (paper section IV): markers detected in the
// colour image, their poses in the camera, and through the extrinsics the base pose in the world.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/core/camera.hpp"
#include "ara/core/image.hpp"
#include "ara/core/params.hpp"
#include "ara/localization/camera_calibration.hpp"

namespace ara::localization {

/// A marker of the map: OpenCV's marker frame (origin at the centre, x right, y up, z out of the face).
struct MapMarker {
  int id = 0;
  std::string dictionary = "DICT_4X4_50";
  double size = 0.08;  // m, side of the black square
  Eigen::Isometry3d T_world_marker = Eigen::Isometry3d::Identity();
};

struct MarkerMap {
  std::vector<MapMarker> markers;
  const MapMarker* find(const std::string& dictionary, int id) const;
};

/// Reads {markers: [{id, dictionary, size, pose: {xyz, rpy}}]}; throws InputError naming the file,
/// key and value (unknown dictionary, duplicate id, size <= 0).
MarkerMap load_marker_map(const std::string& path);
MarkerMap parse_marker_map(const std::string& yaml, const std::string& source);

struct LocalizerParams {
  double border_margin_px = 4.0;
  double min_side_px = 16.0;
  double max_reprojection_px = 1.5;
  double prior_tolerance_deg = 25.0;
  double max_base_height = 0.03;
  double min_marker_distance_rate = 0.01;
  int corner_window_px = 3;
  double duplicate_corner_px = 2.0;
  bool on_marker_surface = true;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, border_margin_px, "px", "a marker with a corner closer than this to the border is cut off: not used");
    ARA_PARAM(v, min_side_px, "px", "smaller markers are too coarse to trust");
    ARA_PARAM(v, max_reprojection_px, "px", "per marker, after PnP");
    ARA_PARAM(v, prior_tolerance_deg, "deg", "the chosen pose's normal must be within this of the expected one");
    ARA_PARAM(v, max_base_height, "m", "the base lies on the marker's surface; farther off, the pose is wrong");
    ARA_PARAM(v, min_marker_distance_rate, "", "OpenCV's minMarkerDistanceRate: candidates whose corners are closer than this times the perimeter are one; OpenCV's 0.05 merges a printed marker's black square with its white margin's outline when the margin is under about 1/20 of the side (5 mm of 80), keeps the margin's and finds no marker");
    ARA_PARAM(v, corner_window_px, "px", "OpenCV's cornerRefinementWinSize, the half-size of the sub-pixel corner refinement's window (OpenCV's default is 5)");
    ARA_PARAM(v, duplicate_corner_px, "px", "the same id detected twice with every corner within this is one detection (found at two threshold windows); overlapping outlines farther apart are judged by their poses, outlines apart are both rejected");
    ARA_PARAM(v, on_marker_surface, "", "the base is put on the marker's surface (its z the surface's normal, its origin on the plane): only x, y and the heading come from the image");
  }

  void validate() const;
};

struct MarkerObservation {
  int id = 0;
  std::string dictionary;
  Eigen::Isometry3d T_camera_marker = Eigen::Isometry3d::Identity();
  double reprojection_px = 0.0;
  bool used = false;
  std::string rejected;  // why not used
};

/// ok: a pose; no_marker: none detected; no_usable_marker: detected, each rejected (see the markers' `rejected`).
enum class LocalizationStatus { ok, no_marker, no_usable_marker };
const char* to_string(LocalizationStatus status);

struct Localization {
  LocalizationStatus status = LocalizationStatus::no_marker;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  // valid when ok
  std::vector<MarkerObservation> markers;
  double reprojection_px = 0.0;  // over all corners used (joint PnP)
  std::string reason;
  explicit operator bool() const { return status == LocalizationStatus::ok; }
};

/// Localizes the base: T_world_base = T_world_marker * T_marker_camera * T_camera_base.
///
/// The planar pose flip: a square seen nearly face-on has two poses that reproject almost equally
/// well (IPPE returns both). The marker lies on the surface the robot stands on, whose normal is the
/// base z axis, so the expected marker normal in the camera is R_camera_base * z: we take the
/// solution whose normal is nearest it and reject the marker when even that one is more than
/// prior_tolerance_deg away, or when it puts the base farther than max_base_height off the marker's
/// plane (small, far markers give such poses). Several markers: one PnP over all their corners.
///
/// With a calibration's distortion the corners are found in the raw image and the poses solved
/// with its coefficients (solvePnP's distortion model; the reprojection check projects through it).
Localization localize(const core::RgbImage& image, const CameraCalibration& camera, const MarkerMap& map,
                      const Eigen::Isometry3d& T_base_camera, const LocalizerParams& params = {});
/// The same for an ideal pinhole camera (no distortion).
Localization localize(const core::RgbImage& image, const core::CameraIntrinsics& intrinsics, const MarkerMap& map,
                      const Eigen::Isometry3d& T_base_camera, const LocalizerParams& params = {});

}  // namespace ara::localization
