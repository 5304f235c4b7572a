#pragma once
// Planar polygons and plate faces (an outline with holes): areas, point queries, validity checks and
// triangulation. Coordinates are metres. Functions that take a polygon throw std::invalid_argument when
// it has fewer than 3 vertices or a non-finite coordinate (or the query point is not finite); the
// *_error functions report problems as text instead of throwing.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ara::core {

/// Simple polygon (m), either orientation, without a repeated closing vertex.
using Polygon2 = std::vector<Eigen::Vector2d>;

/// Signed area (m^2), > 0 when the vertices run counter-clockwise.
double signed_area(const Polygon2& poly);
/// Area (m^2), |signed_area|.
double area(const Polygon2& poly);
/// Why `poly` is not simple (fewer than 3 vertices, non-finite vertex, zero-length edge, edges that fold
/// back, cross or touch, zero area; edges and vertices named by index), or std::nullopt when it is.
std::optional<std::string> simplicity_error(const Polygon2& poly);
/// True when `p` (m) is inside `poly` by the even-odd rule; points on the boundary may go either way.
bool contains(const Polygon2& poly, const Eigen::Vector2d& p);
/// Distance (m, >= 0) from `p` to the nearest edge of `poly`.
double distance_to_boundary(const Polygon2& poly, const Eigen::Vector2d& p);
/// True when `inner` lies strictly inside `outer`: every vertex inside, no edges crossing or touching.
bool inside(const Polygon2& inner, const Polygon2& outer);
/// True when the closed areas of `a` and `b` overlap or touch (edges meet, or one contains the other).
bool overlaps(const Polygon2& a, const Polygon2& b);

/// A plate face: an outline with holes cut through it (m).
struct Region {
  Polygon2 outline;
  std::vector<Polygon2> holes;

  /// Area of the outline minus the holes (m^2).
  double area() const;
  /// The outline's bounding box (m); empty when the outline has no vertices.
  Eigen::AlignedBox2d bounds() const;
  /// True when `p` (m) is inside the outline and not inside any hole.
  bool contains(const Eigen::Vector2d& p) const;
  /// Distance (m, >= 0) from `p` to the nearest outline or hole edge.
  double distance_to_boundary(const Eigen::Vector2d& p) const;
  /// Why the region is invalid (outline or a hole not simple, a hole not strictly inside the outline,
  /// two holes overlapping or touching), or std::nullopt when it is valid.
  std::optional<std::string> validity_error() const;
};

/// Triangles covering a region exactly once.
struct Triangulation {
  std::vector<Eigen::Vector2d> vertices;      // m: outline vertices, then each hole's, in input order
  std::vector<std::array<int, 3>> triangles;  // indices into vertices, counter-clockwise
};

/// Triangulates a valid region by ear clipping after bridging each hole to the outline; keeps every
/// vertex, so it gives vertices + 2 * holes - 2 triangles. Throws std::invalid_argument when invalid.
Triangulation triangulate(const Region& region);

}  // namespace ara::core
