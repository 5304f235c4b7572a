#pragma once
// A Region on a regular grid, for O(1) point-in-region queries: each cell knows whether its centre is
// inside, and cells crossed by an edge keep the edges that cross them for an exact local test.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ara/core/polygon.hpp"

namespace ara::core {

class RegionRaster {
 public:
  RegionRaster() = default;
  /// Grid over the outline's bounding box with square cells of `resolution` (m). The region must be
  /// valid (Region::validity_error); throws std::invalid_argument otherwise or for resolution <= 0.
  RegionRaster(const Region& region, double resolution);

  /// Exact point-in-region test (points on an edge may go either way), O(1) away from edges.
  bool contains(const Eigen::Vector2d& p) const {
    const int c = static_cast<int>(std::floor((p.x() - origin_.x()) * inv_resolution_));
    const int r = static_cast<int>(std::floor((p.y() - origin_.y()) * inv_resolution_));
    if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return false;
    const std::size_t i = static_cast<std::size_t>(r) * cols_ + c;
    if (!(flags_[i] & kBoundary)) return flags_[i] & kInside;
    return contains_near_edge(p, c, r, i);
  }
  /// True when the centre of cell (c, r) is inside the region.
  bool centre_inside(int c, int r) const { return flags_[static_cast<std::size_t>(r) * cols_ + c] & kInside; }
  /// True when an edge of the outline or a hole passes through cell (c, r).
  bool crosses_edge(int c, int r) const { return flags_[static_cast<std::size_t>(r) * cols_ + c] & kBoundary; }
  Eigen::Vector2d cell_centre(int c, int r) const { return origin_ + resolution_ * Eigen::Vector2d(c + 0.5, r + 0.5); }

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return resolution_; }
  /// Lower-left corner of cell (0, 0).
  const Eigen::Vector2d& origin() const { return origin_; }

 private:
  static constexpr std::uint8_t kInside = 1;
  static constexpr std::uint8_t kBoundary = 2;
  bool contains_near_edge(const Eigen::Vector2d& p, int c, int r, std::size_t i) const;

  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 1.0;
  double inv_resolution_ = 1.0;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<std::uint8_t> flags_;
  // Edges crossing each boundary cell, in CSR form: cell i's edges are edges_[offsets_[k]..offsets_[k+1])
  // where k = boundary_index_[i].
  std::vector<std::uint32_t> boundary_index_;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::array<Eigen::Vector2d, 2>> edges_;
};

}  // namespace ara::core
