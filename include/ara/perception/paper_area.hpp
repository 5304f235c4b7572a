#pragma once
// The paper's area availability (Sec. III-A): Algorithm 1 finds boundary points of a planar cloud by
// slicing it, Algorithm 2 checks whether a foot-sized rectangle fits and gives the landing pose.
// Where the paper is ambiguous or literally wrong, the reading chosen is noted at the line and in
// docs/algorithms.md. This is the paper's method as a baseline; it fails by design on some shapes.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include "ara/core/params.hpp"

namespace ara::perception {

/// Points of one planar cloud, in one frame (m).
using Points = std::vector<Eigen::Vector3f>;

struct BoundaryParams {
  double slicing = 0.02;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, slicing, "m", "alpha_s: slice width, Algorithm 1");
  }

  /// Throws core::ParameterError naming the field unless slicing is finite and > 0.
  void validate() const;
};

/// Algorithm 1: boundary points of a planar cloud by slicing it along the frame's x, y and z axes
/// (the paper's planes yz, zx, xy); in each slice of width alpha_s the two points furthest apart are
/// boundary points. Deduplicated (a point found in several slices appears once), in input order.
/// Non-finite points are skipped; fewer than 3 finite points give an empty boundary. Slice i of an
/// axis holds the points with coordinate in [d_min + (i - 1/2) alpha_s, d_min + (i + 1/2) alpha_s),
/// i = 0, 1, ... (the paper starts at i = 1). Distances are measured in the cloud's best-fit plane.
Points estimate_boundary(const Points& plane_points, const BoundaryParams& params);

struct AreaCheckParams {
  int n = 5;
  int m = 3;
  double t = 0.02;
  double length = 0.28;  // l (m): foot length, along e_x (towards the centroid)
  double width = 0.24;   // w (m): foot width, along e_y

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, n, "", "candidate anchor points: the n boundary points closest to the centroid");
    ARA_PARAM(v, m, "", "boundary neighbours per rectangle point");
    ARA_PARAM(v, t, "", "relative distance tolerance (dimensionless), in [0, 1)");
  }

  /// Throws core::ParameterError naming the field and value: n, m >= 1; 0 <= t < 1; l, w > 0.
  void validate() const;
};

struct AreaRectangle {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // N_i, the boundary point as given (m)
  std::array<Eigen::Vector3d, 8> points{};           // R: 4 corners in cyclic order, then the 4 edge midpoints (m)
  std::array<bool, 8> inside{};                      // S_i per point
  bool accepted = false;                             // all 8 inside
};

struct AreaCheckResult {
  bool area_available = false;            // S_am
  std::vector<AreaRectangle> rectangles;  // every rectangle tried, in order (stops at the first accepted)
  int selected = -1;                      // index of the accepted rectangle, -1 if none
  /// Footprint centre (centroid of the 4 corners, m), axes (e_x, e_y, e_z) orthonormal and right-handed:
  /// x from the plane centroid towards the anchor, z the (normalised) plane normal as given.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  /// Algorithm 2 line 25 as written: (x_Rc, y_Rc - l/4, z_Rc), the shift in the cloud's frame (m).
  Eigen::Vector3d paper_position = Eigen::Vector3d::Zero();
  std::string reason;  // why not available, when not
};

/// Algorithm 2: area check and landing pose from the boundary set, the plane's centroid and normal
/// (any length > 0; normalised here). Non-finite boundary points are skipped. A zero or non-finite
/// normal or centroid, or fewer than max(n, m, 3) finite boundary points, give area_available = false
/// with a reason (data problems are outcomes); invalid params throw core::ParameterError.
AreaCheckResult check_area(const Points& boundary, const Eigen::Vector3d& centroid, const Eigen::Vector3d& normal,
                           const AreaCheckParams& params);

namespace detail {

/// Indices (i, j) of two points furthest apart, exactly (convex hull + rotating calipers); (-1, -1)
/// when empty, (0, 0) for one point. Points must be finite. Exposed for tests.
std::pair<int, int> farthest_pair_2d(const std::vector<Eigen::Vector2d>& points);

}  // namespace detail

}  // namespace ara::perception
