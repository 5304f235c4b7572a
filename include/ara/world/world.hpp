#pragma once
// Simulated steel structures: members are plates (a polygon with holes in the member's x-y plane,
// extruded to z in [-thickness, 0]); the top face z = 0 is the surface the robot stands on.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/core/polygon.hpp"

namespace ara::world {

/// Procedural corrosion of a member's top face.
struct Corrosion {
  std::uint64_t seed = 0;
  double coverage = 0.0;  // fraction of the top face's area that is corroded, [0, 1]
  double scale = 0.04;    // m, typical size of a rust patch
};

struct Member {
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_world_member
  core::Region face;                                       // outline and holes in member x-y (m)
  double thickness = 0.01;                                 // m
  std::optional<Corrosion> corrosion;
};

/// An ArUco decal on a member's top face (white quiet zone of one cell around the black border).
struct Marker {
  int id = 0;
  std::string dictionary = "DICT_4X4_50";
  std::string member;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // centre in member face coordinates (m)
  double size = 0.08;                            // m, side of the black square as OpenCV defines it
  double yaw = 0.0;                              // rad, about the member's z axis
};

/// A named camera pose for demos and tests: T_world_camera of the optical frame.
struct View {
  std::string name;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};

struct World {
  std::vector<Member> members;
  std::vector<Marker> markers;
  std::vector<View> views;

  /// Index of the member called `name`, or -1.
  int member_index(const std::string& name) const;
  /// The view called `name`; throws InputError listing the known views when absent.
  const View& view(const std::string& name) const;
};

/// Throws InputError naming the member (or marker) for: empty or duplicate names, a non-positive
/// thickness, an outline that is not simple, a hole that is not simple, outside its outline or
/// overlapping another, corrosion coverage outside [0, 1], a marker with an unknown dictionary, an id
/// outside it, an unknown member, or a decal not fully on steel.
void validate(const World& world);

/// Parses a world file (see docs/world_format.md); the result is validated. Unknown keys, missing
/// keys and wrong types throw InputError naming the file, line and key.
World load_world(const std::string& path);
World parse_world(const std::string& yaml_text, const std::string& source_name);

/// T_world_marker of a decal in OpenCV's marker frame (origin at the centre, x right, y up, z out of
/// the face): the member's face frame turned by the decal's yaw.
Eigen::Isometry3d marker_pose(const World& world, const Marker& marker);

/// A member as a closed triangle mesh in the world frame (top, bottom and side faces).
struct MemberMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};
MemberMesh member_mesh(const Member& member);

/// T_member_world applied to a world point: face coordinates (x, y) and height above the top face.
Eigen::Vector3d to_member(const Member& member, const Eigen::Vector3d& p_world);
/// True when a world point lies on the member's top face (|height| <= tol and inside the region).
bool on_top_face(const Member& member, const Eigen::Vector3d& p_world, double tol = 1e-6);

}  // namespace ara::world
