#include "ara/control/coverage.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::control {

void CoverageParams::validate() const {
  core::require_positive("coverage.camera_footprint", camera_footprint);
  core::require_in_range("coverage.overlap", overlap, 0.0, 0.95);
  core::require_non_negative("coverage.margin", margin);
  core::require_finite("coverage.angle", angle);
  core::require_positive("coverage.step", step);
  core::require_non_negative("coverage.min_lane", min_lane);
}

std::vector<std::vector<Eigen::Vector2d>> coverage_lanes(const core::Region& region, const CoverageParams& p) {
  p.validate();
  if (const auto why = region.validity_error()) throw core::ParameterError("coverage region: " + *why);
  // Work in a frame whose x runs along the lanes.
  const Eigen::Rotation2Dd to_lane(-p.angle), from_lane(p.angle);
  double ymin = 1e300, ymax = -1e300, xmin = 1e300, xmax = -1e300;
  for (const auto& q : region.outline) {
    const Eigen::Vector2d r = to_lane * q;
    ymin = std::min(ymin, r.y()), ymax = std::max(ymax, r.y()), xmin = std::min(xmin, r.x()), xmax = std::max(xmax, r.x());
  }
  std::vector<std::vector<Eigen::Vector2d>> lanes;
  const double spacing = p.spacing();
  const int n = static_cast<int>(std::floor((ymax - ymin - 2 * p.margin) / spacing)) + 1;
  if (ymax - ymin < 2 * p.margin) return lanes;
  // Centre the lanes in the band the margin leaves.
  const double y0 = ymin + p.margin + 0.5 * ((ymax - ymin - 2 * p.margin) - (n - 1) * spacing);
  for (int k = 0; k < n; ++k) {
    const double y = y0 + k * spacing;
    // Walk along the lane; keep the runs of points that are on the region and `margin` from its boundary.
    std::vector<std::vector<Eigen::Vector2d>> runs;
    std::vector<Eigen::Vector2d> run;
    for (double x = xmin; x <= xmax + 1e-12; x += p.step) {
      const Eigen::Vector2d q = from_lane * Eigen::Vector2d(x, y);
      const bool ok = region.contains(q) && region.distance_to_boundary(q) >= p.margin;
      if (ok) {
        run.push_back(q);
      } else if (!run.empty()) {
        runs.push_back(std::move(run));
        run.clear();
      }
    }
    if (!run.empty()) runs.push_back(std::move(run));
    runs.erase(std::remove_if(runs.begin(), runs.end(),
                              [&](const auto& r) { return r.size() < 2 || (r.back() - r.front()).norm() < p.min_lane; }),
               runs.end());
    if (k % 2 == 1) {  // boustrophedon: every other lane runs back
      std::reverse(runs.begin(), runs.end());
      for (auto& r : runs) std::reverse(r.begin(), r.end());
    }
    for (auto& r : runs) lanes.push_back(std::move(r));
  }
  return lanes;
}

}  // namespace ara::control
