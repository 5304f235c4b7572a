#pragma once
// Between ara's types and ROS 1 messages (C++17: ROS 1's message headers do not compile as C++20).
// Every conversion from a message checks it and throws core::InputError saying what is wrong.
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TransformStamped.h>
#include <ros/time.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include "ara/core/cloud.hpp"
#include "ara/core/image.hpp"
#include "ara/kinematics/chain.hpp"
#include "ara/perception/switching.hpp"
#include "ara_msgs/Decision.h"

namespace ara::ros_bridge {

/// Robot time (s, from the run's start) as a ROS stamp; 0 becomes 1 ns (ROS reserves time 0).
ros::Time stamp(double t_s);

/// An organised (or unorganised) cloud as PointCloud2 with float32 x y z, NaN pixels kept.
sensor_msgs::PointCloud2 to_msg(const core::Cloud& cloud, const std_msgs::Header& header);
/// Any PointCloud2 with float32 x, y, z fields (little-endian; other fields ignored), organised if
/// height > 1. Throws InputError on missing fields, wrong types or sizes that do not add up.
core::Cloud from_msg(const sensor_msgs::PointCloud2& msg);

sensor_msgs::Image to_msg(const core::RgbImage& image, const std_msgs::Header& header);

geometry_msgs::Pose to_pose(const Eigen::Isometry3d& T);
/// Throws InputError on a non-finite pose or a quaternion far from unit length.
Eigen::Isometry3d from_pose(const geometry_msgs::Pose& pose);
/// T_parent_child of a transform message; throws InputError as from_pose does.
Eigen::Isometry3d from_transform(const geometry_msgs::TransformStamped& t);
geometry_msgs::TransformStamped to_transform(const Eigen::Isometry3d& T_parent_child, const ros::Time& t, const std::string& parent,
                                             const std::string& child);

/// The robot's URDF as tf: each joint's parent -> child transform at joint angles q (the six arm
/// joints in robot order; fixed joints are static), as robot_state_publisher computes it, for
/// recordings made without one.
class UrdfTree {
 public:
  /// Throws InputError when the file cannot be parsed or lacks the arm's joints.
  explicit UrdfTree(const std::string& urdf_path);
  ~UrdfTree();
  UrdfTree(UrdfTree&&) noexcept;
  const std::string& root() const { return root_; }
  const std::vector<std::string>& arm_joints() const { return arm_joints_; }
  std::vector<geometry_msgs::TransformStamped> moving(const kinematics::JointVector& q, const ros::Time& t) const;
  std::vector<geometry_msgs::TransformStamped> fixed(const ros::Time& t) const;

 private:
  struct Joint;
  std::vector<Joint> joints_;
  std::vector<std::string> arm_joints_;
  std::string root_;
};

sensor_msgs::JointState joint_state(const std::vector<std::string>& names, const kinematics::JointVector& q, const ros::Time& t);

/// The decision as ara_msgs/Decision (poses in the base frame, header as given).
ara_msgs::Decision to_msg(const perception::Decision& d, const std_msgs::Header& header);

/// The paper's Fig. 11 and 12 in RViz, in the base frame: the planes' inliers (one colour each,
/// namespace "planes"), Algorithm 1's boundary ("boundary"), and the footprints: the target (green),
/// the other candidates (yellow) and the paper's rectangle (blue) ("footprints"). Every marker of an
/// earlier frame is deleted first.
visualization_msgs::MarkerArray decision_markers(const perception::SwitchingPerception& perception, const Eigen::Isometry3d& T_base_camera,
                                                 const std_msgs::Header& header, double footprint_length, double footprint_width);

}  // namespace ara::ros_bridge
