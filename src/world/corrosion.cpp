#include "ara/world/corrosion.hpp"

#include <algorithm>
#include <cmath>

#include "ara/core/error.hpp"

namespace ara::world {
namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

float lattice(std::int64_t ix, std::int64_t iy, std::uint64_t seed) {
  const std::uint64_t h = mix(seed ^ mix(static_cast<std::uint64_t>(ix) * 0x632BE59BD9B4E019ull ^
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

CorrosionMap CorrosionMap::generate(const core::Region& face, const Corrosion& spec, double resolution) {
  if (!(resolution > 0)) throw core::InputError("corrosion map resolution must be > 0");
  if (!(spec.coverage >= 0 && spec.coverage <= 1)) throw core::InputError("corrosion coverage must be in [0, 1]");
  Eigen::Vector2d lo = face.outline.front(), hi = face.outline.front();
  for (const auto& p : face.outline) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  CorrosionMap map;
  map.origin_ = lo;
  map.resolution_ = resolution;
  map.cols_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution)));
  map.rows_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution)));
  const std::size_t n = static_cast<std::size_t>(map.cols_) * map.rows_;
  std::vector<float> noise(n, -1.0f);  // -1 marks texels off the face
  std::vector<float> on_face;
  on_face.reserve(n);
  for (int r = 0; r < map.rows_; ++r) {
    for (int c = 0; c < map.cols_; ++c) {
      const Eigen::Vector2d p = lo + resolution * Eigen::Vector2d(c + 0.5, r + 0.5);
      if (!face.contains(p)) continue;
      // Four octaves of value noise: blotches of about `scale` with ragged edges.
      float v = 0.0f, amp = 0.5f;
      double cell = spec.scale;
      for (int o = 0; o < 4; ++o, amp *= 0.5f, cell *= 0.5) v += amp * value_noise(p, cell, spec.seed + 977 * o);
      noise[static_cast<std::size_t>(r) * map.cols_ + c] = v;
      on_face.push_back(v);
    }
  }
  map.mask_.assign(n, 0);
  if (on_face.empty() || spec.coverage <= 0) return map;
  const std::size_t corroded = static_cast<std::size_t>(std::llround(spec.coverage * on_face.size()));
  if (corroded == 0) return map;
  // The `corroded` largest noise values are rust: threshold at that order statistic.
  std::nth_element(on_face.begin(), on_face.begin() + (on_face.size() - corroded), on_face.end());
  const float threshold = on_face[on_face.size() - corroded];
  std::size_t marked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (noise[i] >= threshold && noise[i] >= 0.0f) {
      map.mask_[i] = 1;
      ++marked;
    }
  }
  map.corroded_fraction_ = static_cast<double>(marked) / static_cast<double>(on_face.size());
  return map;
}

}  // namespace ara::world
