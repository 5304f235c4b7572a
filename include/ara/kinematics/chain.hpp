#pragma once
// A serial chain of revolute joints: T_base_tip(q) = O1 R1(q1) O2 R2(q2) ... On Rn(qn) O_tip, with
// Oi the fixed origin of joint i and Ri the rotation about its axis.
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace ara::kinematics {

inline constexpr int kDof = 6;
using JointVector = Eigen::Matrix<double, kDof, 1>;  // rad, in the robot's joint order j1..j6
using Jacobian = Eigen::Matrix<double, 6, kDof>;     // rows: linear (m/rad), angular (rad/rad), in the base frame

struct Joint {
  std::string name;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the previous joint's (rotated) frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit, in the joint's frame
  double lower = 0.0, upper = 0.0;                           // rad
  double velocity = 0.0;                                     // rad/s
  double effort = 0.0;                                       // N m, the URDF's limit
  int robot_index = 0;  // which of the robot's joints j1..j6 this is (the reversed chain runs 6..1)
};

class SerialChain {
 public:
  SerialChain() = default;
  SerialChain(std::string base, std::string tip, std::vector<Joint> joints, Eigen::Isometry3d tip_origin);

  /// The same mechanism from the tip to the base: T_tip_base(q) = T_base_tip(q)^-1, with the
  /// joints in reverse order and their axes negated; joint vectors stay in the robot's order.
  SerialChain reversed() const;

  /// T_base_tip for joint angles q (robot order).
  Eigen::Isometry3d forward(const JointVector& q) const;
  /// Pose and geometric Jacobian (base frame, about the tip's origin) in one pass.
  Eigen::Isometry3d forward(const JointVector& q, Jacobian& jacobian) const;

  bool within_limits(const JointVector& q, double tolerance = 0.0) const;
  JointVector lower() const;   // robot order
  JointVector upper() const;
  JointVector mid_range() const;
  const std::vector<Joint>& joints() const { return joints_; }
  const std::string& base() const { return base_; }
  const std::string& tip() const { return tip_; }
  const Eigen::Isometry3d& tip_origin() const { return tip_origin_; }

 private:
  std::string base_, tip_;
  std::vector<Joint> joints_;  // chain order
  Eigen::Isometry3d tip_origin_ = Eigen::Isometry3d::Identity();
};

/// Pose error between two poses: position (m) and rotation angle (rad).
struct PoseError {
  double position = 0.0;
  double rotation = 0.0;
};
PoseError pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace ara::kinematics
