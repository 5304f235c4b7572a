#pragma once
// The ARA robot model from URDF (urdfdom; no ROS): the arm as serial chains in both directions and
// the collision boxes of its links.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/kinematics/chain.hpp"

namespace ara::kinematics {

struct CollisionBox {
  std::string link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link's frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();            // m
};

struct RobotModel {
  SerialChain a_to_b;  // T_footA_footB(q): foot A standing
  SerialChain b_to_a;  // T_footB_footA(q): foot B standing (the reversed chain)
  std::vector<std::string> chain_links;  // base ... tip, in order
  std::vector<CollisionBox> boxes;
  /// Pose of every link in chain_links in the base (foot A) frame.
  std::vector<Eigen::Isometry3d> link_poses(const JointVector& q) const;

 private:
  friend RobotModel parse_robot_model(const std::string&, const std::string&, const std::string&, const std::string&);
  std::vector<int> link_joint_;              // per chain link: index of the chain joint it follows (-1: base)
  std::vector<Eigen::Isometry3d> link_offset_;  // fixed transform from that joint's rotated frame
};

/// Parses URDF text; throws InputError naming the element (joint, link) for malformed XML, a joint
/// without limits, a loop or a link with two parents, an unknown link, or a chain from `base` to
/// `tip` that is not six revolute joints.
RobotModel parse_robot_model(const std::string& urdf_xml, const std::string& source, const std::string& base = "base_link",
                             const std::string& tip = "foot_b");
RobotModel load_robot_model(const std::string& path, const std::string& base = "base_link", const std::string& tip = "foot_b");

}  // namespace ara::kinematics
