#pragma once
// Coverage paths for inspection: boustrophedon lanes over a surface polygon with holes.
#include <vector>

#include <Eigen/Core>

#include "ara/core/polygon.hpp"
#include "ara/core/params.hpp"

namespace ara::control {

struct CoverageParams {
  double camera_footprint = 0.12;
  double overlap = 0.2;
  double margin = 0.17;
  double angle = 0.0;
  double step = 0.005;
  double min_lane = 0.02;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, camera_footprint, "m", "width of the strip the camera images across a lane");
    ARA_PARAM(v, overlap, "", "fraction of the footprint shared by neighbouring lanes, [0, 1)");
    ARA_PARAM(v, margin, "m", "from the path to every edge and hole, so that both feet stay on steel (half the foot's 0.24 m width plus a 5 cm safety margin)");
    ARA_PARAM(v, angle, "rad", "lane direction in the region's frame");
    ARA_PARAM(v, step, "m", "spacing of the points along a lane");
    ARA_PARAM(v, min_lane, "m", "shorter pieces are dropped");
  }

  /// Throws ParameterError naming the field.
  void validate() const;
  double spacing() const { return camera_footprint * (1.0 - overlap); }
};

/// Lanes (each a polyline, ordered boustrophedon: alternate lanes run in opposite directions)
/// covering the part of `region` at least `margin` from every edge and hole. Each lane is straight;
/// a lane interrupted by a hole's margin becomes two lanes.
std::vector<std::vector<Eigen::Vector2d>> coverage_lanes(const core::Region& region, const CoverageParams& params);

}  // namespace ara::control
