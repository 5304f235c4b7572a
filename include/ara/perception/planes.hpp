#pragma once
// Plane detection (the paper's RANSAC plane detection, get_centroid and get_normal_vector) with each
// plane split into connected pieces: two coplanar slabs with a gap between them are two surfaces.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ara/perception/preprocess.hpp"
#include "ara/core/params.hpp"

namespace ara::perception {

struct PlaneParams {
  double distance_threshold = 0.01;
  int max_iterations = 300;
  double confidence = 0.995;
  int max_planes = 5;
  int min_plane_points = 150;
  double piece_cell = 0.01;
  int min_piece_points = 60;
  std::uint64_t seed = 1;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, distance_threshold, "m", "RANSAC inlier distance (the real robot's value)");
    ARA_PARAM(v, max_iterations, "", "RANSAC iterations at most per plane");
    ARA_PARAM(v, confidence, "", "adaptive stop: probability of one all-inlier sample");
    ARA_PARAM(v, max_planes, "", "planes extracted per frame at most");
    ARA_PARAM(v, min_plane_points, "", "a plane with fewer inliers ends the search");
    ARA_PARAM(v, piece_cell, "m", "grid cell for connectivity; a gap wider than this splits");
    ARA_PARAM(v, min_piece_points, "", "pieces with fewer points are dropped");
    ARA_PARAM(v, seed, "", "RANSAC sampling seed (every frame starts from it)");
  }

  /// Throws ParameterError naming the field.
  void validate() const;
};

/// A connected planar piece in the cloud's frame.
struct Surface {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // m, mean of the inliers (the paper's get_centroid)
  // m, centroid of the piece's area (occupied piece_cell cells), on the plane: unlike the mean of
  // voxel centroids it is not pulled towards where noise makes more voxels.
  Eigen::Vector3d area_centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit, least-squares, towards the sensor (get_normal_vector)
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();   // in-plane axes: p ~ centroid + u axis_u + v axis_v
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();
  Points inliers;
  double area_m2 = 0.0;  // occupied piece_cell^2 cells
  int plane = 0;         // index of the RANSAC plane it came from
};

/// Reusable buffers so that steady-state frames allocate nothing.
class PlaneDetector {
 public:
  /// RANSAC planes in order of size, each split into pieces; `surfaces` is cleared first. Normals
  /// point towards the frame's origin (the sensor).
  void detect(const Points& points, const PlaneParams& params, std::vector<Surface>& surfaces);

 private:
  std::vector<float> x_, y_, z_;  // remaining points, SoA for the inlier counting loop
  std::vector<std::uint8_t> inlier_;
  Points plane_points_;
};

/// Least-squares plane through points: centroid and unit normal (smallest principal axis), with
/// the normal turned towards `towards`. Returns false for fewer than 3 points.
bool fit_plane(const Points& points, const Eigen::Vector3d& towards, Eigen::Vector3d& centroid, Eigen::Vector3d& normal);

}  // namespace ara::perception
