#pragma once
// Procedural corrosion and texture of a member's top face, rasterised in face coordinates on the grid
// of the face's RegionRaster: the ground-truth defect mask and a tone used for shading.
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ara/core/region_raster.hpp"
#include "ara/world/world.hpp"

namespace ara::world {

/// Cell size of face rasters and textures, shared by the renderer and ground-truth checks (m).
inline constexpr double kFaceTexel = 0.002;

/// Smooth value noise in [0, 1] at `xy` (m) with lattice spacing `cell` (m); deterministic in `seed`.
float value_noise(const Eigen::Vector2d& xy, double cell, std::uint64_t seed);

class FaceTexture {
 public:
  FaceTexture() = default;
  /// Tone noise everywhere; with `corrosion`, the `coverage` fraction of the face's cells with the
  /// highest fractal noise are corroded, so the corroded area fraction is exact to one cell.
  FaceTexture(const core::RegionRaster& raster, const std::optional<Corrosion>& corrosion, std::uint64_t tone_seed);

  /// True where the face is corroded (ground truth); false off the grid.
  bool defect_at(const Eigen::Vector2d& xy) const { return is_defect(texel(xy)); }
  /// Shading tone in [0, 1).
  float tone_at(const Eigen::Vector2d& xy) const { return tone_of(texel(xy)); }
  /// Both at once: the packed texel at `xy` (a mid tone, no defect off the grid).
  std::uint8_t texel(const Eigen::Vector2d& xy) const {
    const int c = static_cast<int>(std::floor((xy.x() - origin_.x()) * inv_resolution_));
    const int r = static_cast<int>(std::floor((xy.y() - origin_.y()) * inv_resolution_));
    if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return 64;
    return texels_[static_cast<std::size_t>(r) * cols_ + c];
  }
  static bool is_defect(std::uint8_t texel) { return texel & 0x80; }
  static float tone_of(std::uint8_t texel) { return static_cast<float>(texel & 0x7F) * (1.0f / 128.0f); }
  /// Corroded fraction of the cells whose centre is on the face.
  double corroded_fraction() const { return corroded_fraction_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 1.0;
  double inv_resolution_ = 1.0;
  int cols_ = 0;
  int rows_ = 0;
  double corroded_fraction_ = 0.0;
  std::vector<std::uint8_t> texels_;  // bit 7: corroded; bits 0-6: tone
};

}  // namespace ara::world
