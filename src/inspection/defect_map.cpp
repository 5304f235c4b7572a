#include "ara/inspection/defect_map.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::inspection {

void SurfaceGrid::validate() const {
  if (!T_world_surface.matrix().allFinite()) throw core::ParameterError("defect_map.T_world_surface: not finite");
  core::require_finite("defect_map.origin.x", origin.x());
  core::require_finite("defect_map.origin.y", origin.y());
  core::require_positive("defect_map.cell", cell);
  core::require_in_range("defect_map.cols", cols, 1, 100000);
  core::require_in_range("defect_map.rows", rows, 1, 100000);
}

DefectMap::DefectMap(const SurfaceGrid& grid) : grid_(grid) {
  grid_.validate();
  const std::size_t n = static_cast<std::size_t>(grid_.cols) * grid_.rows;
  defect_votes_.assign(n, 0);
  votes_.assign(n, 0);
}

void DefectMap::add(const Mask& defect, const core::CameraIntrinsics& K, const Eigen::Isometry3d& T_world_camera, const Mask* on_surface,
                    const PoseUncertainty& uncertainty) {
  if (defect.width != K.width || defect.height != K.height)
    throw core::InputError(fmt::format("defect map: a {}x{} mask from a {}x{} camera", defect.width, defect.height, K.width, K.height));
  if (on_surface && (on_surface->width != defect.width || on_surface->height != defect.height))
    throw core::InputError("defect map: the surface mask and the defect mask differ in size");
  if (!T_world_camera.matrix().allFinite()) throw core::InputError("defect map: the camera pose is not finite");
  if (!(uncertainty.position_m >= 0) || !(uncertainty.heading_rad >= 0) || !std::isfinite(uncertainty.position_m) ||
      !std::isfinite(uncertainty.heading_rad))
    throw core::InputError(fmt::format("defect map: the pose's uncertainty must be finite and >= 0 (position {} m, heading {} rad)",
                                       uncertainty.position_m, uncertainty.heading_rad));
  const double c2 = grid_.cell * grid_.cell, s2 = uncertainty.position_m * uncertainty.position_m,
               h2 = uncertainty.heading_rad * uncertainty.heading_rad;
  const Eigen::Isometry3d T_camera_surface = T_world_camera.inverse() * grid_.T_world_surface;
  // The camera must be on the surface's outward side.
  const Eigen::Vector3d eye_in_surface = T_camera_surface.inverse().translation();
  if (eye_in_surface.z() <= 0) return;
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c) {
      const Eigen::Vector2d xy = grid_.centre(c, r);
      const Eigen::Vector3d p = T_camera_surface * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
      if (p.z() <= 1e-6) continue;
      const Eigen::Vector2d uv = K.project(p);
      const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
      if (u < 0 || v < 0 || u >= K.width || v >= K.height) continue;
      if (on_surface && !on_surface->at(u, v)) continue;
      const std::size_t i = static_cast<std::size_t>(r) * grid_.cols + c;
      const float w = static_cast<float>(c2 / (c2 + s2 + p.squaredNorm() * h2));
      votes_[i] += w;
      if (defect.at(u, v)) defect_votes_[i] += w;
    }
}

std::vector<std::int8_t> DefectMap::cells() const {
  std::vector<std::int8_t> out(votes_.size(), -1);
  for (std::size_t i = 0; i < votes_.size(); ++i)
    if (votes_[i] > 0) out[i] = 2 * defect_votes_[i] > votes_[i] ? 1 : 0;
  return out;
}

double DefectMap::seen_fraction() const {
  std::size_t seen = 0;
  for (auto v : votes_) seen += v > 0;
  return static_cast<double>(seen) / static_cast<double>(votes_.size());
}

double DefectMap::defect_fraction() const {
  std::size_t seen = 0, defect = 0;
  for (auto c : cells()) seen += c >= 0, defect += c == 1;
  return seen ? static_cast<double>(defect) / static_cast<double>(seen) : 0.0;
}

core::RgbImage cells_image(int cols, int rows, const std::vector<std::int8_t>& c) {
  if (cols <= 0 || rows <= 0 || c.size() != static_cast<std::size_t>(cols) * rows)
    throw core::InputError(fmt::format("defect map picture: {} cells for {}x{}", c.size(), cols, rows));
  core::RgbImage im(cols, rows);
  const std::uint8_t rgb[3][3] = {{40, 40, 48}, {200, 200, 205}, {170, 60, 20}};
  for (int r = 0; r < rows; ++r)
    for (int col = 0; col < cols; ++col) {
      const auto& k = rgb[c[static_cast<std::size_t>(r) * cols + col] + 1];
      std::uint8_t* px = im.px(col, rows - 1 - r);
      px[0] = k[0], px[1] = k[1], px[2] = k[2];
    }
  return im;
}

}  // namespace ara::inspection
