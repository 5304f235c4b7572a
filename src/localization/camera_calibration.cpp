#include "ara/localization/camera_calibration.hpp"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"

namespace ara::localization {

void CameraCalibration::validate() const {
  intrinsics.validate();
  const std::size_t n = distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    throw core::ParameterError(fmt::format("camera.distortion: OpenCV takes 4, 5, 8, 12 or 14 coefficients, got {}", n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(distortion[i])) throw core::ParameterError(fmt::format("camera.distortion[{}] is not finite", i));
}

namespace {

// A {rows, cols, data} matrix (both formats write it so; OpenCV adds dt and the !!opencv-matrix tag).
std::vector<double> matrix(const core::YamlMap& root, const std::string& key, int& rows, int& cols) {
  const core::YamlMap m = root.map(key);
  rows = m.get<int>("rows");
  cols = m.get<int>("cols");
  std::vector<double> data = m.get<std::vector<double>>("data");
  if (m.has("dt") && m.get<std::string>("dt") != "d" && m.get<std::string>("dt") != "f")
    throw core::InputError(fmt::format("{}: a matrix of doubles or floats (dt d or f) is expected", m.where("dt")));
  if (rows < 0 || cols < 0 || static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) != data.size())
    throw core::InputError(fmt::format("{}: {} numbers for a {} x {} matrix", m.where("data"), data.size(), rows, cols));
  return data;
}

}  // namespace

CameraCalibration parse_camera_calibration(const std::string& text, const std::string& source) {
  // cv::FileStorage's first line, "%YAML:1.0", is not a YAML 1.2 directive: blank it (lines keep their numbers).
  std::string yaml = text;
  if (yaml.rfind("%YAML:", 0) == 0) yaml.replace(0, yaml.find('\n') == std::string::npos ? yaml.size() : yaml.find('\n'), "");
  const core::YamlMap root = core::YamlMap::parse(yaml, source);
  CameraCalibration c;
  c.intrinsics.width = root.get<int>("image_width");
  c.intrinsics.height = root.get<int>("image_height");
  int rows = 0, cols = 0;
  const std::vector<double> K = matrix(root, "camera_matrix", rows, cols);
  if (rows != 3 || cols != 3) throw core::InputError(fmt::format("{}: a 3 x 3 matrix is expected, got {} x {}", root.where("camera_matrix"), rows, cols));
  if (K[1] != 0.0 || K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0)
    throw core::InputError(fmt::format("{}: [fx 0 cx; 0 fy cy; 0 0 1] is expected (no skew), got [{}]", root.where("camera_matrix"),
                                       fmt::join(K, ", ")));
  c.intrinsics.fx = K[0], c.intrinsics.cx = K[2], c.intrinsics.fy = K[4], c.intrinsics.cy = K[5];
  if (root.has("distortion_coefficients")) c.distortion = matrix(root, "distortion_coefficients", rows, cols);
  if (root.has("distortion_model")) {
    c.model = root.get<std::string>("distortion_model");
    const std::size_t wants = c.model == "plumb_bob" ? 5 : c.model == "rational_polynomial" ? 8 : 0;
    if (wants == 0)
      throw core::InputError(fmt::format("{}: '{}' is not supported (plumb_bob or rational_polynomial; equidistant, the fisheye model, is not)",
                                         root.where("distortion_model"), c.model));
    if (c.distortion.size() != wants)
      throw core::InputError(fmt::format("{}: {} takes {} coefficients, got {}", root.where("distortion_coefficients"), c.model, wants,
                                         c.distortion.size()));
  } else {
    c.model = c.distortion.empty() ? "none" : c.distortion.size() <= 5 ? "plumb_bob" : "rational_polynomial";
  }
  bool all_zero = true;
  for (double d : c.distortion) all_zero = all_zero && d == 0.0;
  if (all_zero) c.distortion.clear();
  try {
    c.validate();
  } catch (const core::ParameterError& e) {
    throw core::InputError(fmt::format("{}: {}", source, e.what()));
  }
  return c;
}

CameraCalibration load_camera_calibration(const std::string& path) { return parse_camera_calibration(core::read_text_file(path), path); }

}  // namespace ara::localization
