#pragma once
// Collision checking for jump planning (FCL): the robot's collision boxes against each other and
// against the environment given as plain triangle meshes (from the world file in simulation, from
// perception's surfaces on the robot; this module does not include ara::world).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/kinematics/robot_model.hpp"

namespace ara::planning {

struct Mesh {
  std::string name;
  std::vector<Eigen::Vector3d> vertices;        // m, in the standing foot's (base) frame
  std::vector<std::array<int, 3>> triangles;
};

struct ContactAllowance {
  std::string standing_surface;   // the standing foot's box may touch this mesh
  std::string landing_surface;    // the landing foot's box may touch this mesh (final approach only)
};

struct CollisionReport {
  bool collision = false;
  std::string first;  // "link_a / link_b" or "link / mesh" of the first collision found
};

/// Which foot is the base (standing) frame: foot A (the chain A to B, the jump) or foot B (the
/// reversed chain, the follower's move). Joint vectors are in the robot's order either way.
enum class BaseFoot { a, b };

/// The chain from the base foot to the moving one: a_to_b with foot A standing, b_to_a with foot B.
inline const kinematics::SerialChain& chain_from(const kinematics::RobotModel& robot, BaseFoot base) {
  return base == BaseFoot::a ? robot.a_to_b : robot.b_to_a;
}

class CollisionChecker {
 public:
  /// Robot boxes from the model; `environment` in the base frame, the sole of foot `base`. Links
  /// adjacent along the chain (sharing a joint) are not checked against each other. The standing
  /// foot is `base`, the landing foot the other one (for ContactAllowance).
  CollisionChecker(const kinematics::RobotModel& robot, std::vector<Mesh> environment, BaseFoot base = BaseFoot::a);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// Exactly FCL's answer; bounding-sphere and bounding-box early-outs skip only pairs that are apart.
  CollisionReport check(const kinematics::JointVector& q, const ContactAllowance& allow = {}) const;
  std::size_t pairs_checked() const;
  BaseFoot base() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ara::planning
