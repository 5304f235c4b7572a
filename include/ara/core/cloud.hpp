#pragma once
// The point cloud value type passed between modules (PCL stays out of public headers).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace ara::core {

/// Points in one frame (m). Organised when height > 1: row-major, width * height points, invalid
/// pixels NaN. Unorganised: height == 1 and width == points.size().
struct Cloud {
  int width = 0;
  int height = 1;
  std::vector<Eigen::Vector3f> points;

  bool organised() const { return height > 1; }
  std::size_t size() const { return points.size(); }
  /// Number of points whose three coordinates are finite.
  std::size_t finite_count() const;
  /// Point at image column u, row v of an organised cloud.
  const Eigen::Vector3f& at(int u, int v) const { return points[static_cast<std::size_t>(v) * width + u]; }
};

}  // namespace ara::core
