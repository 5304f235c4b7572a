#include "ara/world/corrosion.hpp"

#include <algorithm>
#include <cmath>

#include "ara/core/error.hpp"
#include "ara/core/random.hpp"

namespace ara::world {
namespace {

using core::mix64;

float lattice(std::int64_t ix, std::int64_t iy, std::uint64_t seed) {
  const std::uint64_t h = mix64(seed ^ mix64(static_cast<std::uint64_t>(ix) * 0x632BE59BD9B4E019ull ^
                                         static_cast<std::uint64_t>(iy) * 0x8CB92BA72F3D8DD7ull));
  return static_cast<float>(h >> 40) * (1.0f / 16777216.0f);
}

float smooth(float t) { return t * t * (3.0f - 2.0f * t); }

}  // namespace

float value_noise(const Eigen::Vector2d& xy, double cell, std::uint64_t seed) {
  const double fx = xy.x() / cell;
  const double fy = xy.y() / cell;
  const double x0 = std::floor(fx);
  const double y0 = std::floor(fy);
  const auto ix = static_cast<std::int64_t>(x0);
  const auto iy = static_cast<std::int64_t>(y0);
  const float tx = smooth(static_cast<float>(fx - x0));
  const float ty = smooth(static_cast<float>(fy - y0));
  const float a = lattice(ix, iy, seed) + tx * (lattice(ix + 1, iy, seed) - lattice(ix, iy, seed));
  const float b = lattice(ix, iy + 1, seed) + tx * (lattice(ix + 1, iy + 1, seed) - lattice(ix, iy + 1, seed));
  return a + ty * (b - a);
}

FaceTexture::FaceTexture(const core::RegionRaster& raster, const std::optional<Corrosion>& corrosion,
                         std::uint64_t tone_seed)
    : origin_(raster.origin()),
      resolution_(raster.resolution()),
      inv_resolution_(1.0 / raster.resolution()),
      cols_(raster.cols()),
      rows_(raster.rows()) {
  if (corrosion && !(corrosion->coverage >= 0 && corrosion->coverage <= 1))
    throw core::InputError("corrosion coverage must be in [0, 1]");
  if (corrosion && !(corrosion->scale > 0)) throw core::InputError("corrosion scale must be > 0");
  const std::size_t n = static_cast<std::size_t>(cols_) * rows_;
  texels_.assign(n, 0);
  std::vector<float> noise(corrosion ? n : 0, -1.0f);  // -1 marks cells off the face
  std::vector<float> on_face;
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols_ + c;
      const Eigen::Vector2d p = raster.cell_centre(c, r);
      const float tone = 0.6f * value_noise(p, 0.012, tone_seed) + 0.4f * value_noise(p, 0.003, tone_seed + 1);
      texels_[i] = static_cast<std::uint8_t>(std::min(127.0f, tone * 128.0f));
      if (!corrosion || !raster.centre_inside(c, r)) continue;
      // Four octaves of value noise: blotches of about `scale` with ragged edges.
      float v = 0.0f, amp = 0.5f;
      double cell = corrosion->scale;
      for (int o = 0; o < 4; ++o, amp *= 0.5f, cell *= 0.5) v += amp * value_noise(p, cell, corrosion->seed + 977 * o);
      noise[i] = v;
      on_face.push_back(v);
    }
  }
  if (!corrosion || on_face.empty() || corrosion->coverage <= 0) return;
  const std::size_t corroded = static_cast<std::size_t>(std::llround(corrosion->coverage * on_face.size()));
  if (corroded == 0) return;
  // The `corroded` largest noise values are rust: threshold at that order statistic.
  std::nth_element(on_face.begin(), on_face.begin() + (on_face.size() - corroded), on_face.end());
  const float threshold = on_face[on_face.size() - corroded];
  std::size_t marked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (noise[i] >= 0.0f && noise[i] >= threshold) {
      texels_[i] |= 0x80;
      ++marked;
    }
  }
  corroded_fraction_ = static_cast<double>(marked) / static_cast<double>(on_face.size());
}

}  // namespace ara::world
