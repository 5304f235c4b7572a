#pragma once
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/kinematics/robot_model.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/world/world.hpp"

namespace ara::app {
/// Draws an executed jump as a PNG from a fixed oblique virtual camera: the world's members, the
/// robot's collision boxes at samples along every commanded motion (blue early, red late; the
/// follower's in orange to purple), the candidate landing footprints (the one landed on green, the
/// others grey), painter's algorithm.
void draw_jump(const std::string& path, const world::World& world, const Eigen::Isometry3d& T_world_base, const kinematics::RobotModel& robot,
               const planning::JumpExecution& execution, const std::vector<planning::LandingCandidate>& candidates,
               const Eigen::Vector2d& footprint);  // length, width (m)
}  // namespace ara::app
