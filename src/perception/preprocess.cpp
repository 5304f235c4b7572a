#include "ara/perception/preprocess.hpp"

#include <cmath>

#include "ara/core/validate.hpp"

namespace ara::perception {

void PreprocessParams::validate() const {
  core::require_in_range("preprocess.pass_axis", pass_axis, 0, 2);
  core::require_ordered("preprocess.pass_min", pass_min, "preprocess.pass_max", pass_max);
  core::require_finite("preprocess.voxel_leaf", voxel_leaf);
  core::require_positive("preprocess.max_abs_coordinate", max_abs_coordinate);
  core::require_in_range("preprocess.pixel_stride", pixel_stride, 1, 16);
  // Voxel keys pack 21 bits per axis.
  if (voxel_leaf > 0) core::require_in_range("preprocess.max_abs_coordinate / voxel_leaf", max_abs_coordinate / voxel_leaf, 0, 1 << 20);
}

namespace {
// floor() without SSE4.1 is a library call; this is the same for |v| < 2^31.
inline std::int32_t floor_to_int(float v) {
  const auto i = static_cast<std::int32_t>(v);
  return i - (v < static_cast<float>(i));
}

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  return x;
}
}  // namespace

std::size_t VoxelGrid::filter(const core::Cloud& cloud, const PreprocessParams& p, Points& out) {
  out.clear();
  const float lo = static_cast<float>(p.pass_min), hi = static_cast<float>(p.pass_max);
  const float bound = static_cast<float>(p.max_abs_coordinate);
  const int axis = p.pass_axis;
  std::size_t passed = 0;
  if (p.voxel_leaf <= 0) {
    for (const auto& q : cloud.points) {
      if (!(q[axis] >= lo && q[axis] <= hi) || !q.allFinite() || q.cwiseAbs().maxCoeff() > bound) continue;
      out.push_back(q);
    }
    return out.size();
  }
  // Open-addressing hash of voxel keys, sized for twice the previous frame's voxels and cleared
  // per frame (a memset of a few hundred KiB); grows when more than half full.
  std::size_t want = 1u << 14;
  while (want < 2 * voxels_.size()) want <<= 1;
  if (slots_.size() < want) slots_.resize(want);
  std::fill(slots_.begin(), slots_.end(), 0u);
  voxels_.clear();
  keys_.clear();
  std::size_t mask = slots_.size() - 1;
  const double leaf = p.voxel_leaf;
  const float leaf_f = static_cast<float>(leaf);
  const float inv = static_cast<float>(1.0 / leaf);
  constexpr std::int64_t kOffset = 1 << 20;  // 21 bits per axis: +-1e6 voxels (max_abs_coordinate bounds it)
  // The voxels of the last few points: depth noise makes neighbouring pixels alternate between a
  // few voxels, and this catches most of them without touching the table.
  constexpr int kRecent = 4;
  std::uint64_t recent_key[kRecent] = {~0ull, ~0ull, ~0ull, ~0ull};
  std::uint32_t recent_voxel[kRecent] = {0, 0, 0, 0};
  int next_recent = 0;
  const bool strided = cloud.organised() && p.pixel_stride > 1 &&
                       cloud.points.size() == static_cast<std::size_t>(cloud.width) * cloud.height;
  const int step = strided ? p.pixel_stride : 1;
  const int rows = strided ? cloud.height : 1;
  const int cols = strided ? cloud.width : static_cast<int>(cloud.points.size());
  for (int row = 0; row < rows; row += step)
  for (int col = 0; col < cols; col += step) {
    const Eigen::Vector3f& q = cloud.points[static_cast<std::size_t>(row) * cols + col];
    // The pass-through test first: NaN compares false, so invalid pixels leave here.
    if (!(q[axis] >= lo && q[axis] <= hi)) continue;
    if (!(std::abs(q.x()) <= bound && std::abs(q.y()) <= bound && std::abs(q.z()) <= bound)) continue;  // also NaN, Inf
    ++passed;
    const std::int32_t ix = floor_to_int(q.x() * inv), iy = floor_to_int(q.y() * inv), iz = floor_to_int(q.z() * inv);
    const std::uint64_t key = (static_cast<std::uint64_t>(ix + kOffset) << 42) |
                              (static_cast<std::uint64_t>(iy + kOffset) << 21) | static_cast<std::uint64_t>(iz + kOffset);
    const float rx = q.x() - static_cast<float>(ix) * leaf_f, ry = q.y() - static_cast<float>(iy) * leaf_f,
                rz = q.z() - static_cast<float>(iz) * leaf_f;
    std::uint32_t last = 0;
    int r = 0;
    while (r < kRecent && recent_key[r] != key) ++r;
    if (r < kRecent) {
      last = recent_voxel[r];
    } else {
      std::size_t h = mix(key) & mask;
      while (slots_[h] != 0 && keys_[slots_[h] - 1] != key) h = (h + 1) & mask;
      if (slots_[h] == 0) {
        voxels_.emplace_back();
        keys_.push_back(key);
        slots_[h] = static_cast<std::uint32_t>(voxels_.size());
        last = static_cast<std::uint32_t>(voxels_.size() - 1);
        if (voxels_.size() * 2 > slots_.size()) {  // keep the load factor below 1/2: grow and rehash
          slots_.assign(slots_.size() * 2, 0u);
          mask = slots_.size() - 1;
          for (std::uint32_t v = 0; v < keys_.size(); ++v) {
            std::size_t g = mix(keys_[v]) & mask;
            while (slots_[g] != 0) g = (g + 1) & mask;
            slots_[g] = v + 1;
          }
        }
      } else {
        last = slots_[h] - 1;
      }
      recent_key[next_recent] = key;
      recent_voxel[next_recent] = last;
      next_recent = (next_recent + 1) & (kRecent - 1);
    }
    Voxel& v = voxels_[last];
    ++v.count;
    v.sum[0] += rx, v.sum[1] += ry, v.sum[2] += rz;
  }
  out.reserve(voxels_.size());
  for (std::size_t i = 0; i < voxels_.size(); ++i) {
    const Voxel& v = voxels_[i];
    const std::uint64_t key = keys_[i];
    const std::int64_t ix = static_cast<std::int64_t>(key >> 42) - kOffset;
    const std::int64_t iy = static_cast<std::int64_t>((key >> 21) & 0x1FFFFF) - kOffset;
    const std::int64_t iz = static_cast<std::int64_t>(key & 0x1FFFFF) - kOffset;
    const float k = 1.0f / static_cast<float>(v.count);
    out.emplace_back(static_cast<float>(ix * leaf + v.sum[0] * k), static_cast<float>(iy * leaf + v.sum[1] * k),
                     static_cast<float>(iz * leaf + v.sum[2] * k));
  }
  return passed;
}

}  // namespace ara::perception
