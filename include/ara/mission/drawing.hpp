#pragma once
// The structure's drawing as the mission knows it: which members exist, where (as drawn: the
// as-built structure differs by its construction error), how they connect, and the surveyed
// ArUco markers. The mission plans its route and its collision world on this, never on the
// simulator's world; the robot's own perception corrects it where it looks.
#include <optional>
#include <string>
#include <vector>
#include <Eigen/Geometry>
#include "ara/core/polygon.hpp"
#include "ara/localization/marker_localizer.hpp"
#include "ara/planning/collision.hpp"
#include "ara/core/params.hpp"

namespace ara::mission {

struct DrawnMember {
  std::string name;
  Eigen::Isometry3d T_world_member = Eigen::Isometry3d::Identity();  // top face z = 0, z = outward normal
  core::Region face;                                                 // m, in member x-y
  planning::Mesh mesh;                                               // world frame (the drawing's)
  /// A foot's footprint fits somewhere on the face: the route visits it (a stiffener's edge does not).
  bool standable = false;
};

struct Drawing {
  std::vector<DrawnMember> members;
  /// links[i]: the members whose faces come within `link_gap_m` of member i's and that a foot can
  /// step across to: a step past a plate's end (parallel faces) or a concave corner (each face's
  /// centre in front of the other's plane); never around an edge to a face behind, such as a web
  /// under its flange.
  std::vector<std::vector<int>> links;
  localization::MarkerMap markers;
  int find(const std::string& name) const;  // -1 when absent
};

struct DrawingParams {
  double link_gap_m = 0.12;
  double footprint_length = 0.28;   // m, robot.yaml's foot_footprint, for `standable`
  double footprint_width = 0.24;    // m

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, link_gap_m, "m", "faces closer than this are linked");
  }

  void validate() const;
};

/// Fills `links` and `standable` from the members' faces; throws InputError on an empty drawing
/// or duplicate names.
void connect(Drawing& drawing, const DrawingParams& params);

/// The member whose top face holds `p_world` within `tol` (m, off the plane and outside the outline),
/// nearest first; -1 when none.
int member_at(const Drawing& drawing, const Eigen::Vector3d& p_world, double tol);

/// The camera pose `T_world_camera` moved so that a plane it measured (point `p` on it and normal
/// `n`, both in the camera frame; n's sign does not matter) lies on the drawn face `T_world_member`:
/// turned about p (where the estimate puts it) so that the plane's normal is the face's, then moved
/// along that normal onto the face. p itself thus moves only along the normal, as the evaluator
/// lays the built face on the drawn one. The plane fixes the camera's distance to the face and its
/// tilt against it; along the face and about its normal the pose stays as given. nullopt when
/// the plane's normal is more than `max_tilt_rad` off the face's (another plane, or a bad fit).
std::optional<Eigen::Isometry3d> camera_on_face(const Eigen::Isometry3d& T_world_camera, const Eigen::Isometry3d& T_world_member,
                                                const Eigen::Vector3d& p, const Eigen::Vector3d& n, double max_tilt_rad);

/// Every member's mesh in the frame of `T_world_base` (p_base = T_base_world p_world).
std::vector<planning::Mesh> environment_in(const Drawing& drawing, const Eigen::Isometry3d& T_world_base);

/// The order in which to visit the standable members from `start` over the links: depth-first,
/// nearest neighbour first, each once (a member reached only through a non-standable one is still
/// reachable: the route steps over it). With `goal`, the shortest chain from start to goal.
/// Members that cannot be reached are left out.
std::vector<int> plan_route(const Drawing& drawing, int start, std::optional<int> goal = std::nullopt);

}  // namespace ara::mission
