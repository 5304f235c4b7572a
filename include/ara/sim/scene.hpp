#pragma once
// From a simulated world to what the planners take: members as collision meshes, in the world or
// in the standing foot's frame, and which member a pose stands on.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/planning/collision.hpp"
#include "ara/world/world.hpp"

namespace ara::sim {

/// A member as a planner's collision mesh (world frame), named after it.
planning::Mesh mesh_of(const world::Member& member);
/// Every member's mesh in the frame of `T_world_base` (points p_base = T_base_world p_world).
std::vector<planning::Mesh> environment_in(const world::World& world, const Eigen::Isometry3d& T_world_base);
/// The first member whose top face holds `T_world_pose`'s origin within `tol` (m), or "" when none.
std::string standing_member(const world::World& world, const Eigen::Isometry3d& T_world_pose, double tol = 2e-3);

}  // namespace ara::sim
