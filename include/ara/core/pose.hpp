#pragma once
// Poses are Eigen::Isometry3d; a transform T_to_from maps points from frame `from` into frame `to`.
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

namespace ara::core {

/// Pose from translation (m) and quaternion (x, y, z, w). The quaternion is normalised; a non-finite
/// value, or a quaternion whose norm is below 1e-9, throws InputError naming the value.
Eigen::Isometry3d pose_from_xyz_quat(const Eigen::Vector3d& xyz, const Eigen::Vector4d& quat_xyzw);
/// Pose from the 7 numbers `x y z qx qy qz qw` (m, unit-less quaternion), normalised as above.
Eigen::Isometry3d pose_from_7(std::span<const double> values);
/// Parses a pose written as 7 whitespace- or comma-separated numbers `x y z qx qy qz qw`.
Eigen::Isometry3d parse_pose(std::string_view text);
/// Pose from translation (m) and fixed-axis roll-pitch-yaw (rad): R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);
/// Fixed-axis roll, pitch, yaw (rad) of a rotation; inverse of the above for |pitch| < pi/2.
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& rotation);
/// The 7 numbers `x y z qx qy qz qw` of a pose, with qw >= 0.
Eigen::Matrix<double, 7, 1> to_7(const Eigen::Isometry3d& pose);
/// A camera pose (optical frame: z forward, x right, y down) at `eye` looking at `target`, with image
/// "up" as close to `up` as possible. Throws InputError when eye == target or `up` is parallel to the
/// view direction.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);
/// Human-readable "x y z | qx qy qz qw".
std::string format_pose(const Eigen::Isometry3d& pose);

}  // namespace ara::core
