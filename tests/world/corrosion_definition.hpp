#pragma once
// The corrosion ground truth computed from its definition (docs/world_format.md), without the
// renderer's FaceTexture: the face in 2 mm cells (kFaceTexel) over its outline's bounding box; at
// each cell whose centre is on the face, four octaves of value noise, octave o with amplitude
// 2^-(o+1), lattice spacing scale / 2^o and seed + 977 o; the round(coverage * cells on the face)
// cells with the highest noise are corroded.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ara/core/polygon.hpp"
#include "ara/world/corrosion.hpp"
#include "ara/world/world.hpp"

namespace ara::world::testing {

class DefinedCorrosion {
 public:
  DefinedCorrosion(const core::Region& face, const std::optional<Corrosion>& corrosion) {
    // The grid: the outline's bounding box from its lower-left corner, in whole cells (one more
    // than needed each way, off the face).
    Eigen::Vector2d lo = face.outline.front(), hi = face.outline.front();
    for (const auto& p : face.outline) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    origin_ = lo;
    cols_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / kFaceTexel)) + 1;
    rows_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / kFaceTexel)) + 1;
    defect_.assign(static_cast<std::size_t>(cols_) * rows_, false);
    if (!corrosion || corrosion->coverage <= 0) return;
    std::vector<float> noise(defect_.size(), -1.0f), on_face;
    for (int r = 0; r < rows_; ++r)
      for (int c = 0; c < cols_; ++c) {
        const Eigen::Vector2d p = origin_ + kFaceTexel * Eigen::Vector2d(c + 0.5, r + 0.5);
        if (!face.contains(p)) continue;
        float v = 0.0f;
        for (int o = 0; o < 4; ++o)
          v += std::ldexp(1.0f, -(o + 1)) * value_noise(p, corrosion->scale / (1 << o), corrosion->seed + 977 * o);
        noise[static_cast<std::size_t>(r) * cols_ + c] = v;
        on_face.push_back(v);
      }
    cells_on_face_ = on_face.size();
    const auto corroded = static_cast<std::size_t>(std::llround(corrosion->coverage * on_face.size()));
    if (corroded == 0) return;
    std::sort(on_face.begin(), on_face.end(), std::greater<float>());
    const float threshold = on_face[corroded - 1];  // the corroded-th largest
    for (std::size_t i = 0; i < noise.size(); ++i) defect_[i] = noise[i] >= 0.0f && noise[i] >= threshold;
  }

  /// True where the definition says the face is corroded; false off the grid.
  bool defect_at(const Eigen::Vector2d& xy) const {
    const int c = static_cast<int>(std::floor((xy.x() - origin_.x()) / kFaceTexel));
    const int r = static_cast<int>(std::floor((xy.y() - origin_.y()) / kFaceTexel));
    if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return false;
    return defect_[static_cast<std::size_t>(r) * cols_ + c];
  }
  Eigen::Vector2d cell_centre(int c, int r) const { return origin_ + kFaceTexel * Eigen::Vector2d(c + 0.5, r + 0.5); }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  std::size_t cells_on_face() const { return cells_on_face_; }

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int cols_ = 0, rows_ = 0;
  std::size_t cells_on_face_ = 0;
  std::vector<bool> defect_;
};

}  // namespace ara::world::testing
