#pragma once
// Localisation against the structure's drawing: the edges of the face the robot stands on, as its
// camera sees them, matched to that face's drawn outline and holes. Point to segment, each point
// paired only with an edge whose outward side (off the steel) it saw, in a robust (Huber)
// Gauss-Newton over the pose in the face's plane. The edges fix what they fix and no more: two
// parallel edges give the heading and the offset across them, not the position along them; the
// answer says which directions of the pose it fixes, each with its standard deviation, so that a
// filter takes only those.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ara/core/params.hpp"
#include "ara/core/polygon.hpp"

namespace ara::localization {

/// A drawn edge in the plane (m) and the unit normal on its side away from the steel.
struct DrawnEdge {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  Eigen::Vector2d outward = Eigen::Vector2d::UnitY();
};

/// The edges of a face (outline and holes) with their outward normals, each vertex mapped by `T`
/// (face coordinates to the plane's). Throws std::invalid_argument for an invalid region.
std::vector<DrawnEdge> drawn_edges(const core::Region& face, const Eigen::Matrix3d& T = Eigen::Matrix3d::Identity());

/// A point seen on a steel edge (m, in the robot's base frame, on the face's plane) and the unit
/// direction, in that frame, in which the steel ended.
struct SeenEdge {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::Vector2d outward = Eigen::Vector2d::UnitX();
};

struct EdgeMatchParams {
  double gate_m = 0.04;
  double max_angle_deg = 45.0;
  double huber_m = 0.004;
  double point_sigma_m = 0.004;
  int independent_points = 40;
  int iterations = 10;
  int min_points = 30;
  double heading_length_m = 0.5;
  double min_sigma_m = 0.005;
  double max_sigma_m = 0.02;
  double max_correction_m = 0.04;
  double max_correction_rad = 0.05;
  double max_rms_m = 0.004;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, gate_m, "m", "a seen point farther than this from every drawn edge (as the estimate puts it) is not one of them");
    ARA_PARAM(v, max_angle_deg, "deg", "between the direction in which the steel was seen to end and a drawn edge's outward normal, for the two to pair");
    ARA_PARAM(v, huber_m, "m", "residuals beyond this weigh less (Huber)");
    ARA_PARAM(v, point_sigma_m, "m", "one seen point's standard deviation across its edge");
    ARA_PARAM(v, independent_points, "", "the points of one frame count as at most this many independent ones (neighbours share their errors)");
    ARA_PARAM(v, iterations, "", "Gauss-Newton steps, each pairing the points again");
    ARA_PARAM(v, min_points, "", "paired points below which a frame says nothing");
    ARA_PARAM(v, heading_length_m, "m", "a heading error counts as its arc at this distance when the fixed directions are chosen");
    ARA_PARAM(v, min_sigma_m, "m", "no direction is known better than this (the drawing's own accuracy; the heading: this over heading_length_m)");
    ARA_PARAM(v, max_sigma_m, "m", "a direction known worse than this is left to the odometry");
    ARA_PARAM(v, max_correction_m, "m", "a match that moves the estimate farther is refused (a wrong pairing)");
    ARA_PARAM(v, max_correction_rad, "rad", "");
    ARA_PARAM(v, max_rms_m, "m", "a match whose paired points lie farther from their edges (rms) is refused: some of them are not the drawn edges (a stain without returns, another member's edge)");
  }
  /// Throws ParameterError naming the field.
  void validate() const;
};

enum class EdgeMatchStatus { ok, too_few_points, unobservable, too_far, inconsistent };
const char* to_string(EdgeMatchStatus s);

struct EdgeMatch {
  EdgeMatchStatus status = EdgeMatchStatus::too_few_points;
  std::string reason;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // (x, y, phi) that pairs the seen edges best
  /// The combinations of the pose that the edges fix (rows h over (x, y, phi)), each with its
  /// standard deviation: h . (pose_true - pose) ~ N(0, sigma^2). At most three; none when not ok.
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> sigmas;
  int points = 0;   // seen points given
  int paired = 0;   // paired with a drawn edge at the end
  double rms_m = 0.0;  // of the paired residuals at the end
};

/// Matches the seen edge points (base frame) of a robot at `pose` (x, y, phi in the plane of
/// `edges`) to the drawn edges. `ok` gives the matched pose and the directions it fixes; otherwise
/// `reason` says why (too few points paired, nothing fixed well enough, a correction beyond the
/// limits). Deterministic; no randomness. Throws InputError for a non-finite pose.
EdgeMatch match_edges(const std::vector<SeenEdge>& seen, const Eigen::Vector3d& pose, const std::vector<DrawnEdge>& edges,
                      const EdgeMatchParams& params);

}  // namespace ara::localization
