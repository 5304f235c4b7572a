#pragma once
// Reference paths on the surface plane: dense polylines with arc length, and the paths of the
// tracking benchmark.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ara::control {

class Path {
 public:
  Path() = default;
  /// From points at most a few mm apart (m); throws InputError for fewer than 2 or non-finite points.
  explicit Path(std::vector<Eigen::Vector2d> points);
  double length() const { return s_.back(); }
  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  /// Point, unit tangent and heading at arc length s (clamped to [0, length]).
  Eigen::Vector2d point_at(double s) const;
  Eigen::Vector2d tangent_at(double s) const;
  /// Closest point to p searched near index `hint` (updated): arc length and signed lateral offset
  /// (left of the path positive). O(window), no allocation.
  double project(const Eigen::Vector2d& p, std::size_t& hint, double* lateral = nullptr, std::size_t window = 200) const;
  /// Exact distance from p to the polyline (a full search; for metrics).
  double distance(const Eigen::Vector2d& p) const;

 private:
  std::size_t segment_at(double s) const;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> s_;
};

/// The benchmark's paths, starting at the origin heading +x, sampled every 5 mm:
/// straight (1 m), arc (radius 0.3 m, 90 deg), s-curve (two 90 deg arcs of 0.25 m, opposite), and
/// lawnmower (coverage_lanes' boustrophedon over a 0.6 x 0.4 m safe band, lanes 0.1 m apart, joined
/// by half circles).
Path make_path(const std::string& name);

/// Appends to `points` a straight segment to `to`, or an arc, sampled every `step` (m).
void append_line(std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& to, double step = 0.005);
void append_arc(std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& centre, double radius, double from_angle,
                double to_angle, double step = 0.005);

}  // namespace ara::control
