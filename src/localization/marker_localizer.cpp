#include "ara/localization/marker_localizer.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <utility>

#include <fmt/format.h>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "ara/core/aruco.hpp"
#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::localization {

const MapMarker* MarkerMap::find(const std::string& dictionary, int id) const {
  for (const auto& m : markers)
    if (m.id == id && m.dictionary == dictionary) return &m;
  return nullptr;
}

const char* to_string(LocalizationStatus s) {
  switch (s) {
    case LocalizationStatus::ok: return "ok";
    case LocalizationStatus::no_marker: return "no_marker";
    case LocalizationStatus::no_usable_marker: return "no_usable_marker";
  }
  return "no_marker";
}

void LocalizerParams::validate() const {
  core::require_non_negative("localizer.border_margin_px", border_margin_px);
  core::require_positive("localizer.min_side_px", min_side_px);
  core::require_positive("localizer.max_reprojection_px", max_reprojection_px);
  core::require_in_range("localizer.prior_tolerance_deg", prior_tolerance_deg, 0, 90);
  core::require_positive("localizer.max_base_height", max_base_height);
  core::require_in_range("localizer.min_marker_distance_rate", min_marker_distance_rate, 0.0, 1.0);
  core::require_in_range("localizer.corner_window_px", corner_window_px, 1, 50);
  core::require_non_negative("localizer.duplicate_corner_px", duplicate_corner_px);
}

MarkerMap parse_marker_map(const std::string& yaml, const std::string& source) {
  const core::YamlMap root = core::YamlMap::parse(yaml, source);
  MarkerMap map;
  std::set<std::pair<std::string, int>> seen;
  for (const core::YamlMap& m : root.maps("markers", true)) {
    MapMarker k;
    k.id = m.get<int>("id");
    k.dictionary = m.get_or<std::string>("dictionary", k.dictionary);
    k.size = m.get<double>("size");
    k.T_world_marker = core::read_pose(m.map("pose"));
    m.finish();
    if (!core::aruco_dictionary(k.dictionary))
      throw core::InputError(fmt::format("{}: unknown dictionary '{}'", m.where("dictionary"), k.dictionary));
    if (!(k.size > 0)) throw core::InputError(fmt::format("{}: size must be > 0, got {}", m.where("size"), k.size));
    if (!seen.insert({k.dictionary, k.id}).second)
      throw core::InputError(fmt::format("{}: marker {} of {} appears twice", m.where("id"), k.id, k.dictionary));
    map.markers.push_back(k);
  }
  root.finish();
  if (map.markers.empty()) throw core::InputError(fmt::format("{}: the map has no markers", source));
  return map;
}

MarkerMap load_marker_map(const std::string& path) { return parse_marker_map(core::read_text_file(path), path); }

namespace {

Eigen::Isometry3d from_cv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at<double>(r, c);
    T.translation()[r] = tvec.at<double>(r);
  }
  return T;
}

// The marker's corners in its own frame, in OpenCV's order (top-left, top-right, bottom-right,
// bottom-left; y up).
std::vector<cv::Point3d> marker_corners(double size) {
  const double h = size / 2;
  return {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

double farthest_corner(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  double apart = 0;
  for (int c = 0; c < 4; ++c) apart = std::max<double>(apart, cv::norm(a[c] - b[c]));
  return apart;
}

// Drops each detection whose every corner lies within same_px of an earlier one of the same id.
void drop_repeats(std::vector<int>& ids, std::vector<std::vector<cv::Point2f>>& corners, double same_px) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    bool repeat = false;
    for (std::size_t j = 0; j < kept && !repeat; ++j) repeat = ids[j] == ids[i] && farthest_corner(corners[i], corners[j]) <= same_px;
    if (!repeat) ids[kept] = ids[i], corners[kept] = corners[i], ++kept;
  }
  ids.resize(kept), corners.resize(kept);
}

// For each detection, why it is rejected: its id also detected at another place, neither outline's
// centre inside the other's; "" for the others (overlapping outlines of one id: the poses judge them).
std::vector<std::string> ids_at_two_places(const std::vector<int>& ids, const std::vector<std::vector<cv::Point2f>>& corners) {
  std::vector<std::string> out(ids.size());
  auto centre_inside = [&](std::size_t a, std::size_t b) {
    const cv::Point2f centre = (corners[a][0] + corners[a][1] + corners[a][2] + corners[a][3]) / 4;
    return cv::pointPolygonTest(corners[b], centre, false) >= 0;
  };
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (ids[j] == ids[i] && !centre_inside(i, j) && !centre_inside(j, i))
        out[i] = out[j] = fmt::format("detected twice, {:.0f} px apart (two markers with one id, or a false decode)",
                                      farthest_corner(corners[i], corners[j]));
  return out;
}

}  // namespace

Localization localize(const core::RgbImage& image, const core::CameraIntrinsics& K, const MarkerMap& map,
                      const Eigen::Isometry3d& T_base_camera, const LocalizerParams& params) {
  CameraCalibration pinhole;
  pinhole.intrinsics = K;
  return localize(image, pinhole, map, T_base_camera, params);
}

Localization localize(const core::RgbImage& image, const CameraCalibration& calibration, const MarkerMap& map,
                      const Eigen::Isometry3d& T_base_camera, const LocalizerParams& params) {
  params.validate();
  calibration.validate();
  const core::CameraIntrinsics& K = calibration.intrinsics;
  if (!T_base_camera.matrix().allFinite()) throw core::InputError("localize: extrinsics T_base_camera are not finite");
  if (image.width != K.width || image.height != K.height)
    throw core::InputError(fmt::format("localize: the image is {}x{} but the intrinsics are for {}x{}", image.width, image.height,
                                       K.width, K.height));
  Localization out;
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  const cv::Matx33d camera(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  const cv::Mat distortion = calibration.distortion.empty() ? cv::Mat::zeros(1, 5, CV_64F) : cv::Mat(calibration.distortion, true).reshape(1, 1);
  auto detector = cv::aruco::DetectorParameters::create();
  detector->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  detector->minMarkerDistanceRate = params.min_marker_distance_rate;
  detector->cornerRefinementWinSize = params.corner_window_px;
  // The standing surface's normal, seen from the camera: the prior that resolves the planar flip.
  const Eigen::Vector3d expected_normal = T_base_camera.linear().transpose() * Eigen::Vector3d::UnitZ();

  std::vector<cv::Point3d> world_points;
  std::vector<cv::Point2d> image_points;
  int best = -1;  // index into out.markers
  std::set<std::string> dictionaries;
  for (const auto& m : map.markers) dictionaries.insert(m.dictionary);
  std::vector<MapMarker> used_markers;
  struct Candidate {  // a marker that passed every check
    std::size_t index;  // into out.markers
    const MapMarker* known;
    std::vector<cv::Point2d> image;
    double base_height;
  };
  std::vector<Candidate> candidates;
  for (const std::string& name : dictionaries) {
    const auto dict = cv::aruco::getPredefinedDictionary(static_cast<cv::aruco::PREDEFINED_DICTIONARY_NAME>(*core::aruco_dictionary(name)));
    std::vector<int> ids;
    std::vector<std::vector<cv::Point2f>> corners;
    cv::aruco::detectMarkers(gray, dict, corners, ids, detector);
    // One marker can come back more than once (minMarkerDistanceRate 0.01 keeps what OpenCV's 0.05
    // merged): its black square found at two of the adaptive threshold's window sizes, corners within
    // a pixel or two (the real photographs of tests/localization/test_real_photos.cpp: one is kept),
    // or overlapping outlines decoded as the same id (rendered printed markers: contours inside the
    // black border, 86-92 % of its side face-on at 0.3 m, or a thin white margin's outline around it;
    // the renderer's decals: quads 3-5 px apart). Those are judged by their poses below: the one that
    // puts the base nearest the marker's surface is the marker's (a wrong outline is a wrong size, so
    // a wrong distance). The same id at two places apart is two markers with one id, or a false
    // decode: neither can be trusted.
    drop_repeats(ids, corners, params.duplicate_corner_px);
    const std::vector<std::string> twice = ids_at_two_places(ids, corners);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      MarkerObservation o;
      o.id = ids[i];
      o.dictionary = name;
      if (!twice[i].empty()) {
        o.rejected = twice[i];
        out.markers.push_back(o);
        continue;
      }
      const MapMarker* known = map.find(name, ids[i]);
      if (!known) {
        o.rejected = "not in the map";
        out.markers.push_back(o);
        continue;
      }
      // Cut off by the border, or too small to trust.
      bool near_border = false;
      double min_side = 1e9;
      for (int c = 0; c < 4; ++c) {
        const cv::Point2f& p = corners[i][c];
        near_border |= p.x < params.border_margin_px || p.y < params.border_margin_px ||
                       p.x > image.width - 1 - params.border_margin_px || p.y > image.height - 1 - params.border_margin_px;
        min_side = std::min<double>(min_side, cv::norm(corners[i][c] - corners[i][(c + 1) % 4]));
      }
      if (near_border) {
        o.rejected = "at the image border (possibly cut off)";
        out.markers.push_back(o);
        continue;
      }
      if (min_side < params.min_side_px) {
        o.rejected = fmt::format("too small ({:.1f} px side)", min_side);
        out.markers.push_back(o);
        continue;
      }
      std::vector<cv::Point2d> img(corners[i].begin(), corners[i].end());
      std::vector<cv::Mat> rvecs, tvecs;
      std::vector<double> errors;
      cv::solvePnPGeneric(marker_corners(known->size), img, camera, distortion, rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE,
                          cv::noArray(), cv::noArray(), errors);
      int chosen = -1;
      double chosen_angle = 1e9;
      for (std::size_t s = 0; s < rvecs.size(); ++s) {
        const Eigen::Isometry3d T = from_cv(rvecs[s], tvecs[s]);
        const double a = angle_deg(T.linear().col(2), expected_normal);
        if (a < chosen_angle) chosen_angle = a, chosen = static_cast<int>(s);
      }
      if (chosen < 0) {
        o.rejected = "no pose";
        out.markers.push_back(o);
        continue;
      }
      o.T_camera_marker = from_cv(rvecs[chosen], tvecs[chosen]);
      o.reprojection_px = errors.size() > static_cast<std::size_t>(chosen) ? errors[chosen] : 0.0;
      const double base_height = (o.T_camera_marker.inverse() * T_base_camera.inverse()).translation().z();
      if (chosen_angle > params.prior_tolerance_deg) {
        o.rejected = fmt::format("its normal is {:.0f} deg from the standing surface's", chosen_angle);
      } else if (std::abs(base_height) > params.max_base_height) {
        o.rejected = fmt::format("it puts the base {:.3f} m off the marker's surface", base_height);
      } else if (o.reprojection_px > params.max_reprojection_px) {
        o.rejected = fmt::format("reprojection error {:.2f} px", o.reprojection_px);
      } else {
        o.used = true;
        candidates.push_back({out.markers.size(), known, img, base_height});
      }
      out.markers.push_back(o);
    }
  }
  // Of overlapping outlines of one marker, the one whose pose puts the base nearest its surface
  // (the first of equals).
  auto nearer = [](const Candidate& a, const Candidate& b) {
    return std::pair(std::abs(a.base_height), a.index) < std::pair(std::abs(b.base_height), b.index);
  };
  for (const Candidate& c : candidates)
    for (const Candidate& d : candidates)
      if (d.known == c.known && nearer(d, c)) {
        out.markers[c.index].used = false;
        out.markers[c.index].rejected = fmt::format(
            "another outline of the same marker puts the base nearer its surface ({:.3f} m against {:.3f} m)", std::abs(c.base_height),
            std::abs(d.base_height));
        break;
      }
  for (const Candidate& c : candidates) {
    const MarkerObservation& o = out.markers[c.index];
    if (!o.used) continue;
    const auto local = marker_corners(c.known->size);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d w = c.known->T_world_marker * Eigen::Vector3d(local[k].x, local[k].y, local[k].z);
      world_points.emplace_back(w.x(), w.y(), w.z());
      image_points.push_back(c.image[k]);
    }
    used_markers.push_back(*c.known);
    if (best < 0 || o.reprojection_px < out.markers[best].reprojection_px) best = static_cast<int>(c.index);
  }
  if (used_markers.empty()) {
    out.status = out.markers.empty() ? LocalizationStatus::no_marker : LocalizationStatus::no_usable_marker;
    out.reason = out.markers.empty() ? "no marker detected" : "no usable marker: " + out.markers.front().rejected;
    return out;
  }
  // Start from the best single marker; with several, refine over all corners at once.
  const MarkerObservation& first = out.markers[best];
  Eigen::Isometry3d T_world_camera = map.find(first.dictionary, first.id)->T_world_marker * first.T_camera_marker.inverse();
  if (used_markers.size() > 1) {
    const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
    cv::Mat R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R.at<double>(r, c) = T_camera_world.linear()(r, c);
      tvec.at<double>(r) = T_camera_world.translation()[r];
    }
    cv::Rodrigues(R, rvec);
    cv::solvePnP(world_points, image_points, camera, distortion, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
    T_world_camera = from_cv(rvec, tvec).inverse();
  }
  auto reprojection = [&](const Eigen::Isometry3d& T_world_cam, std::vector<cv::Point2d>& projected) {
    const Eigen::Isometry3d T_camera_world = T_world_cam.inverse();
    std::vector<cv::Point3d> in_camera;
    for (const auto& w : world_points) {
      const Eigen::Vector3d p = T_camera_world * Eigen::Vector3d(w.x, w.y, w.z);
      in_camera.emplace_back(p.x(), p.y(), p.z());
    }
    cv::projectPoints(in_camera, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera, distortion, projected);
  };
  Eigen::Isometry3d T_world_base = T_world_camera * T_base_camera.inverse();
  if (params.on_marker_surface) {
    // The base stands on the best marker's surface: its z is that surface's normal and its origin
    // lies on it, so only x, y and the heading on that plane are unknown. Gauss-Newton on the
    // reprojection of every used corner over those three, from the free pose put on the plane (a
    // marker seen face-on fixes its own tilt worst of all: 1-2 deg at 0.5 m for an 8 cm marker, and
    // through the camera's height that tilt moves the base).
    const Eigen::Isometry3d& T_world_plane = map.find(first.dictionary, first.id)->T_world_marker;
    const Eigen::Isometry3d T_plane_base = T_world_plane.inverse() * T_world_base;
    Eigen::Vector3d s(T_plane_base.translation().x(), T_plane_base.translation().y(),
                      std::atan2(T_plane_base.linear()(1, 0) - T_plane_base.linear()(0, 1), T_plane_base.linear()(0, 0) + T_plane_base.linear()(1, 1)));
    auto base_of = [&](const Eigen::Vector3d& x) {
      return Eigen::Isometry3d(T_world_plane * Eigen::Translation3d(x[0], x[1], 0) * Eigen::AngleAxisd(x[2], Eigen::Vector3d::UnitZ()));
    };
    const int n = static_cast<int>(world_points.size());
    auto residuals = [&](const Eigen::Vector3d& x) {
      std::vector<cv::Point2d> pr;
      reprojection(base_of(x) * T_base_camera, pr);
      Eigen::VectorXd r(2 * n);
      for (int i = 0; i < n; ++i) r[2 * i] = pr[i].x - image_points[i].x, r[2 * i + 1] = pr[i].y - image_points[i].y;
      return r;
    };
    for (int it = 0; it < 10; ++it) {
      const Eigen::VectorXd r = residuals(s);
      Eigen::MatrixXd J(2 * n, 3);
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d[k] = 1e-6;
        J.col(k) = (residuals(s + d) - residuals(s - d)) / 2e-6;
      }
      const Eigen::Vector3d step = (J.transpose() * J + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(-J.transpose() * r);
      s += step;
      if (step.head<2>().norm() < 1e-8 && std::abs(step[2]) < 1e-8) break;
    }
    T_world_base = base_of(s);
    T_world_camera = T_world_base * T_base_camera;
  }
  // Reprojection over all used corners.
  std::vector<cv::Point2d> projected;
  reprojection(T_world_camera, projected);
  double sum = 0;
  for (std::size_t i = 0; i < world_points.size(); ++i) sum += std::hypot(projected[i].x - image_points[i].x, projected[i].y - image_points[i].y);
  out.reprojection_px = sum / world_points.size();
  out.T_world_base = T_world_base;
  out.status = LocalizationStatus::ok;
  return out;
}

}  // namespace ara::localization
