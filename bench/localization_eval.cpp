#include "localization_eval.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <opencv2/imgproc.hpp>

#include "ara/core/pose.hpp"
#include "ara/localization/marker_localizer.hpp"
#include "ara/world/builders.hpp"
#include "ara/world/rgbd_camera.hpp"

namespace ara::bench {
namespace {

struct Stats {
  std::vector<double> position_mm, yaw_deg;
  int views = 0, poses = 0;
  static double pct(std::vector<double> v, double p) {
    if (v.empty()) return -1;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
  }
  nlohmann::json json() const {
    return {{"views", views},
            {"poses", poses},
            {"position_mm", {{"median", pct(position_mm, 0.5)}, {"p95", pct(position_mm, 0.95)}, {"max", pct(position_mm, 1.0)}}},
            {"yaw_deg", {{"median", pct(yaw_deg, 0.5)}, {"p95", pct(yaw_deg, 0.95)}, {"max", pct(yaw_deg, 1.0)}}}};
  }
};

// The robot's base for a camera pose: on the floor below the camera, z up, x along the view's heading.
Eigen::Isometry3d base_under(const Eigen::Isometry3d& T_world_camera) {
  Eigen::Vector3d x = T_world_camera.linear().col(2);
  x.z() = 0;
  if (x.norm() < 1e-6) x = -T_world_camera.linear().col(1), x.z() = 0;  // looking straight down: image up is forward
  x.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(2) = Eigen::Vector3d::UnitZ();
  T.linear().col(1) = Eigen::Vector3d::UnitZ().cross(x);
  T.translation() = Eigen::Vector3d(T_world_camera.translation().x(), T_world_camera.translation().y(), 0);
  return T;
}

}  // namespace

nlohmann::json evaluate_localization(const LocalizationEvalOptions& o) {
  world::World w;
  w.members.push_back(world::plate("floor", Eigen::Isometry3d::Identity(), 3.0, 3.0, 0.012, {}, world::Corrosion{o.seed, 0.2, 0.04}));
  w.markers.push_back(world::Marker{3, "DICT_4X4_50", "floor", {0, 0}, 0.08, 0.3});
  localization::MarkerMap map;
  map.markers.push_back(localization::MapMarker{3, "DICT_4X4_50", 0.08, world::marker_pose(w, w.markers[0])});
  const world::RgbdCamera camera(w, world::CameraModel{});
  const core::CameraIntrinsics& K = camera.model().intrinsics;
  std::mt19937_64 rng(o.seed);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const double bins[] = {0.3, 0.45, 0.55, 0.7, 0.85, 1.0001};
  std::vector<Stats> by_distance(5);
  Stats cut, occluded;
  const int n_cut = std::max(1, o.views / 3), n_occ = std::max(1, o.views / 3);
  for (int v = 0; v < o.views + n_cut + n_occ; ++v) {
    const bool is_cut = v >= o.views && v < o.views + n_cut, is_occ = v >= o.views + n_cut;
    const double d = uniform(0.3, 1.0), tilt = uniform(0, 60) * std::numbers::pi / 180, az = uniform(0, 2 * std::numbers::pi);
    const Eigen::Vector3d eye = d * Eigen::Vector3d(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt));
    const double roll = uniform(-0.5, 0.5);
    const Eigen::Vector3d up(std::cos(az + std::numbers::pi + roll), std::sin(az + std::numbers::pi + roll), 0);
    // Aim somewhere near the marker so that it is not always in the image centre.
    Eigen::Isometry3d T_world_camera = core::look_at(eye, Eigen::Vector3d(uniform(-0.05, 0.05), uniform(-0.05, 0.05), 0) * d, up);
    if (is_cut) {
      // Turn the camera so that the marker's centre lands on an image border: part of it is outside.
      const Eigen::Vector3d c_cam = T_world_camera.inverse() * Eigen::Vector3d::Zero();
      const int side = static_cast<int>(uniform(0, 4));
      const double u = side == 0 ? 0.0 : side == 1 ? K.width - 1.0 : uniform(100, K.width - 100);
      const double vv = side == 2 ? 0.0 : side == 3 ? K.height - 1.0 : uniform(100, K.height - 100);
      const Eigen::Vector3d want = K.ray(u, vv).normalized(), have = c_cam.normalized();
      T_world_camera.linear() = T_world_camera.linear() * Eigen::Quaterniond::FromTwoVectors(want, have).toRotationMatrix();
    }
    world::RgbdFrame frame = camera.render(T_world_camera, o.seed + v);
    cv::Mat img(frame.rgb.height, frame.rgb.width, CV_8UC3, frame.rgb.data.data());
    if (is_occ) {
      // A dark bar over part of the marker.
      const Eigen::Vector2d c = K.project(T_world_camera.inverse() * Eigen::Vector3d::Zero());
      const double r = 0.04 * K.fx / d;
      cv::rectangle(img, cv::Point(static_cast<int>(c.x() - r * 1.5), static_cast<int>(c.y() + uniform(-0.6, 0.2) * r)),
                    cv::Point(static_cast<int>(c.x() + r * 1.5), static_cast<int>(c.y() + r * 1.5)), cv::Scalar(40, 40, 40), cv::FILLED);
    }
    const double sigma = uniform(0.0, 1.2);
    if (sigma > 0.3) cv::GaussianBlur(img, img, cv::Size(0, 0), sigma);
    cv::Mat noise(img.size(), CV_16SC3);
    cv::randn(noise, 0, 2.0);
    cv::Mat noisy;
    img.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(img, CV_8UC3);

    const Eigen::Isometry3d T_world_base = base_under(T_world_camera);
    const Eigen::Isometry3d T_base_camera = T_world_base.inverse() * T_world_camera;
    const localization::Localization loc = localization::localize(frame.rgb, K, map, T_base_camera, o.localizer);
    Stats& s = is_cut ? cut : is_occ ? occluded : by_distance[std::upper_bound(std::begin(bins), std::end(bins), d) - std::begin(bins) - 1];
    ++s.views;
    if (loc.status != localization::LocalizationStatus::ok) continue;
    ++s.poses;
    s.position_mm.push_back(1000 * (loc.T_world_base.translation() - T_world_base.translation()).norm());
    const Eigen::Vector3d x_est = loc.T_world_base.linear().col(0), x_true = T_world_base.linear().col(0);
    s.yaw_deg.push_back(std::abs(std::atan2(x_true.cross(x_est).z(), x_true.dot(x_est))) * 180 / std::numbers::pi);
  }
  nlohmann::json out_bins = nlohmann::json::array();
  for (int b = 0; b < 5; ++b) {
    nlohmann::json j = by_distance[b].json();
    j["distance_m"] = {bins[b], std::min(1.0, bins[b + 1])};
    out_bins.push_back(j);
  }
  return {{"seed", o.seed}, {"distance_bins", out_bins}, {"at_0.5m", out_bins[1]}, {"cut_off", cut.json()}, {"occluded", occluded.json()}};
}

}  // namespace ara::bench
