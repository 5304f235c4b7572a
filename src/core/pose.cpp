#include "ara/core/pose.hpp"

#include <charconv>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "ara/core/error.hpp"

namespace ara::core {
namespace {
constexpr const char* kFieldNames[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
}

Eigen::Isometry3d pose_from_xyz_quat(const Eigen::Vector3d& xyz, const Eigen::Vector4d& quat_xyzw) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(xyz[i])) throw InputError(fmt::format("pose {} is not finite: {}", kFieldNames[i], xyz[i]));
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(quat_xyzw[i]))
      throw InputError(fmt::format("pose {} is not finite: {}", kFieldNames[3 + i], quat_xyzw[i]));
  // Scaled by the largest component first: the norm of (1e200, 0, 0, 1) overflows to inf, and
  // dividing by it gave the zero quaternion, that is the identity rotation.
  const double largest = quat_xyzw.cwiseAbs().maxCoeff();
  const Eigen::Vector4d scaled = largest > 0 ? Eigen::Vector4d(quat_xyzw / largest) : quat_xyzw;
  if (largest * scaled.norm() < 1e-9)
    throw InputError(fmt::format("pose quaternion ({}, {}, {}, {}) has zero norm", quat_xyzw[0], quat_xyzw[1],
                                 quat_xyzw[2], quat_xyzw[3]));
  const Eigen::Vector4d unit = scaled.normalized();
  const Eigen::Quaterniond q(unit[3], unit[0], unit[1], unit[2]);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = xyz;
  return pose;
}

Eigen::Isometry3d pose_from_7(std::span<const double> v) {
  if (v.size() != 7) throw InputError(fmt::format("a pose needs 7 numbers (x y z qx qy qz qw), got {}", v.size()));
  return pose_from_xyz_quat({v[0], v[1], v[2]}, {v[3], v[4], v[5], v[6]});
}

Eigen::Isometry3d parse_pose(std::string_view text) {
  std::vector<double> values;
  size_t i = 0;
  while (i < text.size()) {
    if (text[i] == ' ' || text[i] == ',' || text[i] == '\t' || text[i] == '\n') {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != ',' && text[j] != '\t' && text[j] != '\n') ++j;
    const std::string_view token = text.substr(i, j - i);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size()) {
      const std::string name = values.size() < 7 ? kFieldNames[values.size()] : "extra value";
      throw InputError(fmt::format("pose '{}': {} is not a number: '{}'", text, name, token));
    }
    values.push_back(value);
    i = j;
  }
  if (values.size() != 7)
    throw InputError(fmt::format("pose '{}': needs 7 numbers (x y z qx qy qz qw), got {}", text, values.size()));
  return pose_from_7(values);
}

Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(xyz[i])) throw InputError(fmt::format("pose xyz[{}] is not finite: {}", i, xyz[i]));
    if (!std::isfinite(rpy[i])) throw InputError(fmt::format("pose rpy[{}] is not finite: {}", i, rpy[i]));
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = xyz;
  return pose;
}

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Matrix<double, 7, 1> to_7(const Eigen::Isometry3d& pose) {
  Eigen::Quaterniond q(pose.rotation());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  Eigen::Matrix<double, 7, 1> out;
  out << pose.translation(), q.x(), q.y(), q.z(), q.w();
  return out;
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = target - eye;
  if (!forward.allFinite() || forward.norm() < 1e-12)
    throw InputError("look_at: eye and target must be finite and distinct");
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x_raw = z.cross(up);  // camera x (right) = forward x up, as y points down
  if (!x_raw.allFinite() || x_raw.norm() < 1e-9) throw InputError("look_at: 'up' is parallel to the view direction");
  const Eigen::Vector3d x = x_raw.normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

std::string format_pose(const Eigen::Isometry3d& pose) {
  const auto v = to_7(pose);
  return fmt::format("{:.4f} {:.4f} {:.4f} | {:.5f} {:.5f} {:.5f} {:.5f}", v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
}

}  // namespace ara::core
