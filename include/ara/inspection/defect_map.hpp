#pragma once
// A corrosion map of one member's surface: segmented images projected onto the surface with the
// camera pose, merged by a majority vote per cell, each vote weighted by how well its pose is known.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "ara/core/camera.hpp"
#include "ara/core/image.hpp"
#include "ara/inspection/segnet.hpp"

namespace ara::inspection {

struct SurfaceGrid {
  Eigen::Isometry3d T_world_surface = Eigen::Isometry3d::Identity();  // the surface is its z = 0 plane, z = outward normal
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // m, lower-left corner of the grid in surface coordinates
  double cell = 0.004;  // m
  int cols = 0, rows = 0;
  /// Throws ParameterError naming the field.
  void validate() const;
  Eigen::Vector2d centre(int col, int row) const { return origin + cell * Eigen::Vector2d(col + 0.5, row + 0.5); }
};

/// A picture of per-cell values (as DefectMap::cells: -1 dark, 0 light grey, 1 rust red), row 0 at
/// the top; for maps and their ground truth alike.
core::RgbImage cells_image(int cols, int rows, const std::vector<std::int8_t>& cells);

/// How well a camera pose is known: the standard deviations of its position along the surface (m)
/// and of its rotation about the surface's normal (rad). A vote from range r weighs
/// cell^2 / (cell^2 + position^2 + (r heading)^2): 1 for a pose known exactly.
struct PoseUncertainty {
  double position_m = 0.0;
  double heading_rad = 0.0;
};

class DefectMap {
 public:
  explicit DefectMap(const SurfaceGrid& grid);
  /// Adds one segmented image taken from T_world_camera (optical frame). Every cell whose centre is
  /// in front of the camera, on the camera's side of the surface and inside the image votes with
  /// the mask pixel it projects to. `on_surface` (optional, the mask's size, > 0 = the pixel sees
  /// this surface) excludes occluders and other members. Each vote is weighted by `uncertainty`
  /// (PoseUncertainty; the default: every vote alike). Throws InputError on size mismatches and on
  /// an uncertainty that is negative or not finite.
  void add(const Mask& defect, const core::CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_world_camera,
           const Mask* on_surface = nullptr, const PoseUncertainty& uncertainty = {});
  /// Per cell (row-major, row 0 at origin.y): -1 never seen, 0 healthy, 1 defect (the weighted
  /// majority of its votes; a tie is healthy).
  std::vector<std::int8_t> cells() const;
  double seen_fraction() const;    // of all cells
  double defect_fraction() const;  // of the seen cells
  /// cells_image of cells().
  core::RgbImage image() const { return cells_image(grid_.cols, grid_.rows, cells()); }
  const SurfaceGrid& grid() const { return grid_; }

 private:
  SurfaceGrid grid_;
  std::vector<float> defect_votes_, votes_;  // summed weights
};

}  // namespace ara::inspection
