#pragma once
// Pinhole camera intrinsics of the optical frame (z forward, x right, y down).
#include <Eigen/Core>
#include "ara/core/params.hpp"

namespace ara::core {

/// Defaults: ASUS Xtion Pro Live depth camera at 640 x 480.
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 570.3;
  double fy = 570.3;
  double cx = 319.5;
  double cy = 239.5;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, width, "px", "");
    ARA_PARAM(v, height, "px", "");
    ARA_PARAM(v, fx, "px", "");
    ARA_PARAM(v, fy, "px", "");
    ARA_PARAM(v, cx, "px", "");
    ARA_PARAM(v, cy, "px", "");
  }

  /// Throws ParameterError naming the field: sizes in [1, 16384], focal lengths > 0, finite centre.
  void validate() const;
  /// Ray through pixel centre (u, v) scaled so that its z is 1: a point at depth z is z * ray(u, v).
  Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  /// Pixel coordinates of a point in the optical frame (z > 0).
  Eigen::Vector2d project(const Eigen::Vector3d& p) const { return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy}; }
};

}  // namespace ara::core
