#pragma once
// Where a known plane ends in an organised depth cloud: the steel's edges as the camera sees them,
// for localisation against the drawing (localization/edge_matcher.hpp). Each sampled pixel's ray
// meets the plane at a point that is either on the steel (a return on the plane), off it (no
// return, or one behind the plane: the ray passed where the steel would be), or unknown (a return
// in front: something hides it; or the plane's point is outside the depth range). An edge is a run
// of on-plane samples followed, along a row or a column, by a run of off samples. The image's
// border and the depth range end no run, so they make no edge, nor does something standing on the
// plate; a lone dropout is shorter than a run.
#include <vector>

#include <Eigen/Core>

#include "ara/core/camera.hpp"
#include "ara/core/cloud.hpp"
#include "ara/core/params.hpp"

namespace ara::perception {

struct PlaneEdgeParams {
  int stride = 2;
  int run = 3;
  double on_tolerance_m = 0.012;
  double behind_m = 0.02;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, stride, "px", "every stride-th pixel of every stride-th row is classified");
    ARA_PARAM(v, run, "", "samples on the plane, then this many off it, along a row or column, make an edge");
    ARA_PARAM(v, on_tolerance_m, "m", "a return this close to the plane is on it");
    ARA_PARAM(v, behind_m, "m", "a return this much deeper than the plane's point passed it (off the steel)");
  }
  /// Throws ParameterError naming the field.
  void validate() const;
};

/// A point on the plane's edge and the unit direction, in the plane, in which the plane ended
/// (both in the cloud's frame).
struct PlaneEdgePoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d outward = Eigen::Vector3d::UnitX();
};

/// The edges of the plane through `on_plane` with normal `normal` (the cloud's optical frame)
/// where its points lie at depths (optical z) in [min_depth, max_depth]. Each edge point lies
/// halfway between the last on-plane sample's plane point and the first off one's. Throws
/// InputError when the cloud is not organised with the intrinsics' size, or the plane is not finite.
std::vector<PlaneEdgePoint> plane_edges(const core::Cloud& cloud, const core::CameraIntrinsics& K, const Eigen::Vector3d& on_plane,
                                        const Eigen::Vector3d& normal, double min_depth, double max_depth, const PlaneEdgeParams& params);

}  // namespace ara::perception
