#pragma once
// A camera's calibration as real cameras come with it: the pinhole intrinsics and the lens
// distortion, read from a ROS camera_info YAML (camera_calibration_parsers' format, what
// `rosrun camera_calibration cameracalibrator.py` writes) or an OpenCV calibration file
// (cv::FileStorage YAML, `%YAML:1.0` and `!!opencv-matrix`, what OpenCV's calibration sample writes).
#include <string>
#include <vector>

#include "ara/core/camera.hpp"

namespace ara::localization {

struct CameraCalibration {
  core::CameraIntrinsics intrinsics;
  /// OpenCV's order: k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]] (4, 5, 8, 12 or 14
  /// numbers; ROS's plumb_bob is the first five, rational_polynomial the first eight). Empty: none.
  std::vector<double> distortion;
  std::string model = "none";  // "plumb_bob", "rational_polynomial" or "none"

  /// Throws ParameterError naming what is wrong (the intrinsics', a count of coefficients OpenCV
  /// does not take, a non-finite coefficient).
  void validate() const;
};

/// Reads either format (told apart by their keys, which are the same: image_width, image_height,
/// camera_matrix {rows, cols, data}, distortion_coefficients {rows, cols, data}; ROS adds
/// distortion_model). Other keys (camera_name, rectification_matrix, projection_matrix, ...) are
/// ignored. Throws InputError naming the file, line and key: a missing key, a matrix that is not
/// 3x3 or a camera matrix with skew or a wrong last row, a model other than plumb_bob or
/// rational_polynomial (equidistant, the fisheye model, is not supported), a coefficient count that
/// does not match rows x cols or the model.
CameraCalibration parse_camera_calibration(const std::string& text, const std::string& source);
CameraCalibration load_camera_calibration(const std::string& path);

}  // namespace ara::localization
