#include "perception_viz.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ara/core/error.hpp"

namespace ara::app {
namespace {
constexpr int kSize = 700;          // px per panel
constexpr double kScale = 500.0;    // px per m
const cv::Scalar kColours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148}, {75, 86, 140}};

cv::Point top(const Eigen::Vector3d& p) {  // base x up the image, base y to the left
  return {static_cast<int>(kSize / 2 - p.y() * kScale), static_cast<int>(kSize - 40 - p.x() * kScale)};
}
cv::Point side(const Eigen::Vector3d& p) {  // base x to the right, z up
  return {static_cast<int>(kSize + 40 + p.x() * kScale), static_cast<int>(kSize / 2 - p.z() * kScale)};
}
void footprint(cv::Mat& img, const Eigen::Isometry3d& pose, double l, double w, const cv::Scalar& colour, int thickness) {
  const Eigen::Vector3d c[4] = {pose * Eigen::Vector3d(l / 2, w / 2, 0), pose * Eigen::Vector3d(-l / 2, w / 2, 0),
                                pose * Eigen::Vector3d(-l / 2, -w / 2, 0), pose * Eigen::Vector3d(l / 2, -w / 2, 0)};
  for (int i = 0; i < 4; ++i) cv::line(img, top(c[i]), top(c[(i + 1) % 4]), colour, thickness, cv::LINE_AA);
}
}  // namespace

void draw_decision(const std::string& path, const perception::SwitchingPerception& perception,
                   const Eigen::Isometry3d& T_base_camera) {
  const perception::Decision& d = perception.last();
  const auto& P = perception.params();
  cv::Mat img(kSize, 2 * kSize, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::line(img, {kSize, 0}, {kSize, kSize}, {0, 0, 0}, 1);
  const auto& surfaces = perception.surfaces();
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const cv::Scalar colour = kColours[i % 6];
    for (const auto& q : surfaces[i].inliers) {
      const Eigen::Vector3d b = T_base_camera * q.cast<double>();
      cv::circle(img, top(b), 1, colour, -1);
      cv::circle(img, side(b), 1, colour, -1);
    }
    const auto& r = d.surfaces[i];
    cv::putText(img, fmt::format("{}: h {:+.3f} m, {:.1f} deg{}", i, r.height_m, r.attitude_deg, r.standing ? " standing" : ""),
                {kSize + 10, 20 + 18 * static_cast<int>(i)}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
  }
  // Side view: the base height (Fig. 12).
  cv::line(img, side({-0.1, 0, P.base_height}), side({1.3, 0, P.base_height}), {0, 0, 0}, 1);
  cv::putText(img, "base height", side({0.0, 0, P.base_height + 0.01}), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
  // Algorithm 1's boundary set and Algorithm 2's rectangles (Fig. 11).
  for (const auto& q : d.paper.boundary) cv::circle(img, top(q.cast<double>()), 2, {0, 0, 0}, -1);
  for (std::size_t k = 0; k < d.paper.area.rectangles.size(); ++k) {
    const auto& rect = d.paper.area.rectangles[k];
    const cv::Scalar colour = rect.accepted ? cv::Scalar(0, 170, 0) : cv::Scalar(0, 0, 220);
    for (int i = 0; i < 4; ++i)
      cv::line(img, top(T_base_camera * rect.points[i]), top(T_base_camera * rect.points[(i + 1) % 4]), colour, 1, cv::LINE_AA);
  }
  // Ours.
  for (const auto& c : d.candidates) footprint(img, c.pose, P.footing.length, P.footing.width, {200, 200, 0}, 1);
  if (d.target) {
    footprint(img, d.target->pose, P.footing.length, P.footing.width, {200, 60, 0}, 2);
    const Eigen::Vector3d o = d.target->pose.translation();
    cv::arrowedLine(img, top(o), top(o + 0.1 * d.target->pose.linear().col(0)), {0, 0, 255}, 2);
    cv::arrowedLine(img, top(o), top(o + 0.1 * d.target->pose.linear().col(1)), {0, 160, 0}, 2);
    cv::circle(img, side(o), 5, {200, 60, 0}, 2);
  }
  cv::putText(img, fmt::format("mode {}  (paper S = {})", perception::to_string(d.mode), d.paper.switch_on ? 1 : 0),
              {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "top view, base frame (x up)", {10, kSize - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
  cv::putText(img, "side view (x right, z up)", {kSize + 10, kSize - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
  cv::circle(img, top({0, 0, 0}), 4, {0, 0, 0}, -1);
  if (!cv::imwrite(path, img)) throw core::InputError(fmt::format("{}: cannot write image", path));
}

}  // namespace ara::app
