#include "ara/perception/preprocess.hpp"

#include <cmath>

#include "ara/core/validate.hpp"

namespace ara::perception {

void PreprocessParams::validate() const {
  core::require_in_range("preprocess.pass_axis", pass_axis, 0, 2);
  core::require_ordered("preprocess.pass_min", pass_min, "preprocess.pass_max", pass_max);
  core::require_finite("preprocess.voxel_leaf", voxel_leaf);
  core::require_positive("preprocess.max_abs_coordinate", max_abs_coordinate);
}

namespace {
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
  // Open-addressing hash of voxel keys; generations avoid clearing the table between frames.
  const std::size_t want = std::max<std::size_t>(1024, cloud.points.size() / 2);
  if (slots_.size() < want) {
    std::size_t n = 1;
    while (n < want) n <<= 1;
    slots_.assign(n, Slot{});
    generation_ = 0;
  }
  if (++generation_ == 0) {  // wrapped: reset the stamps
    for (auto& s : slots_) s.generation = 0;
    generation_ = 1;
  }
  used_.clear();
  std::size_t mask = slots_.size() - 1;
  const double inv = 1.0 / p.voxel_leaf;
  constexpr std::int64_t kOffset = 1 << 20;  // 21 bits per axis: +-1e6 voxels
  for (const auto& q : cloud.points) {
    // The pass-through test first: NaN compares false, so invalid pixels leave here.
    if (!(q[axis] >= lo && q[axis] <= hi)) continue;
    if (!q.allFinite() || q.cwiseAbs().maxCoeff() > bound) continue;
    ++passed;
    const auto ix = static_cast<std::int64_t>(std::floor(q.x() * inv)) + kOffset;
    const auto iy = static_cast<std::int64_t>(std::floor(q.y() * inv)) + kOffset;
    const auto iz = static_cast<std::int64_t>(std::floor(q.z() * inv)) + kOffset;
    const std::uint64_t key = (static_cast<std::uint64_t>(ix) << 42) | (static_cast<std::uint64_t>(iy) << 21) |
                              static_cast<std::uint64_t>(iz);
    std::size_t h = mix(key) & mask;
    while (true) {
      Slot& s = slots_[h];
      if (s.generation != generation_) {
        s.generation = generation_;
        s.key = key;
        s.count = 1;
        s.sum[0] = q.x(), s.sum[1] = q.y(), s.sum[2] = q.z();
        used_.push_back(static_cast<std::uint32_t>(h));
        break;
      }
      if (s.key == key) {
        ++s.count;
        s.sum[0] += q.x(), s.sum[1] += q.y(), s.sum[2] += q.z();
        break;
      }
      h = (h + 1) & mask;
    }
    if (used_.size() * 2 > slots_.size()) {  // keep the load factor below 1/2: grow and rehash
      std::vector<Slot> old;
      old.swap(slots_);
      slots_.assign(old.size() * 2, Slot{});
      const std::size_t m2 = slots_.size() - 1;
      std::vector<std::uint32_t> order;
      order.reserve(used_.size());
      for (const auto idx : used_) {
        std::size_t g = mix(old[idx].key) & m2;
        while (slots_[g].generation == generation_) g = (g + 1) & m2;
        slots_[g] = old[idx];
        order.push_back(static_cast<std::uint32_t>(g));
      }
      used_.swap(order);
      mask = m2;
    }
  }
  out.reserve(used_.size());
  for (const auto idx : used_) {
    const Slot& s = slots_[idx];
    const double k = 1.0 / s.count;
    out.emplace_back(static_cast<float>(s.sum[0] * k), static_cast<float>(s.sum[1] * k), static_cast<float>(s.sum[2] * k));
  }
  return passed;
}

}  // namespace ara::perception
