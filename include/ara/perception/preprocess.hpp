#pragma once
// Pre-processing of an RGB-D cloud: NaN/Inf removal, pass-through filter and voxel downsampling in
// one pass over the points (the paper's pass-through filtering and downsampling, section III-A).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ara/core/cloud.hpp"
#include "ara/core/params.hpp"

namespace ara::perception {

using Points = std::vector<Eigen::Vector3f>;

struct PreprocessParams {
  int pass_axis = 2;
  double pass_min = 0.45;
  double pass_max = 1.0;
  double voxel_leaf = 0.005;
  double max_abs_coordinate = 100.0;
  int pixel_stride = 2;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, pass_axis, "", "axis of the pass-through filter in the cloud's frame: 0 x, 1 y, 2 z");
    ARA_PARAM(v, pass_min, "m", "keep points with pass_min <= p[axis] <= pass_max. The real robot used [0.5, 0.72] with its camera mount; with ours (config/robot.yaml) that band is only 0.31 m deep on level steel, too little to see a landing 7 cm lower whole, so ours is [0.45, 1.0].");
    ARA_PARAM(v, pass_max, "m", "see pass_min");
    ARA_PARAM(v, voxel_leaf, "m", "cube side of the voxel grid; <= 0 disables downsampling");
    ARA_PARAM(v, max_abs_coordinate, "m", "points beyond are dropped as corrupt");
    ARA_PARAM(v, pixel_stride, "", "Organised clouds only: use every pixel_stride-th pixel of every pixel_stride-th row. The sensor's pixels (1-2 mm apart at 0.5-1 m) are finer than the 5 mm voxels, so stride 2 still hits every voxel, at a quarter of the work; 1 is PCL's VoxelGrid exactly.");
  }

  /// Throws ParameterError naming the field.
  void validate() const;
};

/// Reusable buffers so that steady-state frames allocate nothing.
class VoxelGrid {
 public:
  /// Filters `cloud` and writes the voxel centroids (PCL VoxelGrid semantics: the mean of the points
  /// in each occupied voxel) to `out`, in order of first occurrence. Returns the number of points
  /// that passed the filters before downsampling.
  std::size_t filter(const core::Cloud& cloud, const PreprocessParams& params, Points& out);

 private:
  struct Voxel {
    float sum[3] = {0, 0, 0};  // relative to the voxel's corner, so float keeps full precision
    std::uint32_t count = 0;
  };
  // Open addressing: voxel index + 1, 0 empty. 4 bytes a slot keep the table in L2 cache.
  std::vector<std::uint32_t> slots_;
  std::vector<Voxel> voxels_;  // this frame's, in first-occurrence order
  std::vector<std::uint64_t> keys_;
};

}  // namespace ara::perception
