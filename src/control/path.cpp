#include "ara/control/path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "ara/control/coverage.hpp"
#include "ara/core/error.hpp"

namespace ara::control {

Path::Path(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  if (points_.size() < 2) throw core::InputError(fmt::format("a path needs at least 2 points, got {}", points_.size()));
  s_.assign(points_.size(), 0.0);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].allFinite()) throw core::InputError(fmt::format("path point {} is not finite", i));
    if (i > 0) s_[i] = s_[i - 1] + (points_[i] - points_[i - 1]).norm();
  }
  if (!(s_.back() > 0)) throw core::InputError("a path must have a length > 0");
}

std::size_t Path::segment_at(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t i = it == s_.begin() ? 0 : static_cast<std::size_t>(it - s_.begin()) - 1;
  return std::min(i, points_.size() - 2);
}

Eigen::Vector2d Path::point_at(double s) const {
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segment_at(s);
  const double len = s_[i + 1] - s_[i];
  const double t = len > 0 ? (s - s_[i]) / len : 0.0;
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

Eigen::Vector2d Path::tangent_at(double s) const {
  const std::size_t i = segment_at(std::clamp(s, 0.0, length()));
  const Eigen::Vector2d d = points_[i + 1] - points_[i];
  return d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
}

double Path::project(const Eigen::Vector2d& p, std::size_t& hint, double* lateral, std::size_t window) const {
  const std::size_t lo = hint > window ? hint - window : 0;
  const std::size_t hi = std::min(points_.size() - 1, hint + window);
  double best = std::numeric_limits<double>::infinity(), best_s = 0, best_lat = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    const Eigen::Vector2d a = points_[i], d = points_[i + 1] - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * d;
    const double dist = (p - q).norm();
    if (dist < best) {
      best = dist;
      best_s = s_[i] + t * std::sqrt(len2);
      const Eigen::Vector2d n(-d.y(), d.x());
      best_lat = (p - q).dot(n) >= 0 ? dist : -dist;
      hint = i;
    }
  }
  if (lateral) *lateral = best_lat;
  return best_s;
}

double Path::distance(const Eigen::Vector2d& p) const {
  std::size_t hint = points_.size() / 2;
  double lat = 0;
  project(p, hint, &lat, points_.size());
  return std::abs(lat);
}

void append_line(std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& to, double step) {
  const Eigen::Vector2d from = points.empty() ? to : points.back();
  const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / step)));
  for (int i = 1; i <= n; ++i) points.push_back(from + (to - from) * (static_cast<double>(i) / n));
  if (points.size() == 1) points.push_back(to);
}

void append_arc(std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& c, double r, double a0, double a1, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) * r / step)));
  for (int i = (points.empty() ? 0 : 1); i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    points.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
}

Path make_path(const std::string& name) {
  constexpr double pi = std::numbers::pi;
  std::vector<Eigen::Vector2d> p = {{0, 0}};
  if (name == "straight") {
    append_line(p, {1.0, 0});
  } else if (name == "arc") {
    append_arc(p, {0, 0.3}, 0.3, -pi / 2, 0);  // left turn, radius 0.3 m
  } else if (name == "s-curve") {
    append_arc(p, {0, 0.25}, 0.25, -pi / 2, 0);          // left 90 deg, ends at (0.25, 0.25) heading +y
    append_arc(p, {0.5, 0.25}, 0.25, pi, pi / 2);        // right 90 deg, ends at (0.5, 0.5) heading +x
  } else if (name == "lawnmower") {
    // The coverage planner's lanes over a plate whose safe band (a 0.17 m margin) is 0.6 x 0.4 m,
    // 0.1 m apart, joined by half circles.
    CoverageParams cp;
    cp.camera_footprint = 0.125, cp.overlap = 0.2;
    core::Region plate;
    plate.outline = {{-cp.margin, -cp.margin}, {0.6 + cp.margin, -cp.margin}, {0.6 + cp.margin, 0.4 + cp.margin}, {-cp.margin, 0.4 + cp.margin}};
    const auto lanes = coverage_lanes(plate, cp);
    p.clear();
    for (std::size_t k = 0; k < lanes.size(); ++k) {
      const Eigen::Vector2d a = lanes[k].front(), b = lanes[k].back();
      if (p.empty()) p.push_back(a);
      append_line(p, b);
      if (k + 1 < lanes.size()) {
        const double r = 0.5 * (lanes[k + 1].front().y() - b.y());
        const Eigen::Vector2d c(b.x(), b.y() + r);
        if (b.x() > a.x())
          append_arc(p, c, r, -pi / 2, pi / 2);       // turn left at the right end
        else
          append_arc(p, c, r, -pi / 2, -3 * pi / 2);  // turn right at the left end
      }
    }
  } else {
    throw core::InputError(fmt::format("unknown path '{}' (straight, arc, s-curve, lawnmower)", name));
  }
  return Path(std::move(p));
}

}  // namespace ara::control
