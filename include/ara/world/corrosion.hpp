#pragma once
// Procedural corrosion: a ground-truth defect mask of a member's top face, rasterised in face
// coordinates, and the value noise that textures steel.
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ara/core/polygon.hpp"
#include "ara/world/world.hpp"

namespace ara::world {

/// Smooth value noise in [0, 1] at `xy` (m) with lattice spacing `cell` (m); deterministic in `seed`.
float value_noise(const Eigen::Vector2d& xy, double cell, std::uint64_t seed);

/// Defect mask of one face: texel (c, r) covers x in origin.x + [c, c+1) * resolution, likewise y.
class CorrosionMap {
 public:
  CorrosionMap() = default;
  /// Rasterises fractal noise over the face and marks as corroded the `coverage` fraction of the
  /// face's texels with the highest noise, so the corroded area fraction is exact to one texel.
  static CorrosionMap generate(const core::Region& face, const Corrosion& spec, double resolution = 0.002);

  bool empty() const { return cols_ == 0; }
  /// True where the face is corroded; false outside the raster.
  bool defect_at(const Eigen::Vector2d& xy) const {
    const int c = static_cast<int>(std::floor((xy.x() - origin_.x()) / resolution_));
    const int r = static_cast<int>(std::floor((xy.y() - origin_.y()) / resolution_));
    if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return false;
    return mask_[static_cast<std::size_t>(r) * cols_ + c] != 0;
  }
  /// Fraction of the texels whose centre lies on the face that are corroded.
  double corroded_fraction() const { return corroded_fraction_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  /// Row-major, 1 = corroded; row r covers y from origin.y + r * resolution.
  const std::vector<std::uint8_t>& mask() const { return mask_; }

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 0.002;
  int cols_ = 0;
  int rows_ = 0;
  double corroded_fraction_ = 0.0;
  std::vector<std::uint8_t> mask_;
};

}  // namespace ara::world
