#include "ara/kinematics/chain.hpp"

#include <cmath>
#include <stdexcept>

namespace ara::kinematics {

SerialChain::SerialChain(std::string base, std::string tip, std::vector<Joint> joints, Eigen::Isometry3d tip_origin)
    : base_(std::move(base)), tip_(std::move(tip)), joints_(std::move(joints)), tip_origin_(tip_origin) {
  if (joints_.size() != kDof) throw std::invalid_argument("SerialChain: expected 6 revolute joints");
}

SerialChain SerialChain::reversed() const {
  // T^-1 = O_tip^-1 R6(-q6) O6^-1 ... R1(-q1) O1^-1: joint k of the reversed chain is joint n-1-k,
  // with origin O_{n-k}^-1 applied after... regrouped as O'_k R'_k with O'_0 = O_tip^-1 and
  // O'_k = O_{n-k}^-1 for k >= 1; the last fixed transform is O1^-1.
  std::vector<Joint> r;
  const int n = static_cast<int>(joints_.size());
  for (int k = 0; k < n; ++k) {
    Joint j = joints_[n - 1 - k];
    j.origin = k == 0 ? tip_origin_.inverse() : joints_[n - k].origin.inverse();
    j.axis = -j.axis;
    r.push_back(j);
  }
  return SerialChain(tip_, base_, r, joints_[0].origin.inverse());
}

Eigen::Isometry3d SerialChain::forward(const JointVector& q) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (const Joint& j : joints_) {
    T = T * j.origin;
    T.linear() = T.linear() * Eigen::AngleAxisd(q[j.robot_index], j.axis).toRotationMatrix();
  }
  return T * tip_origin_;
}

Eigen::Isometry3d SerialChain::forward(const JointVector& q, Jacobian& jacobian) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 3, kDof> axes, points;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    const Joint& j = joints_[k];
    T = T * j.origin;
    axes.col(k) = T.linear() * j.axis;
    points.col(k) = T.translation();
    T.linear() = T.linear() * Eigen::AngleAxisd(q[j.robot_index], j.axis).toRotationMatrix();
  }
  T = T * tip_origin_;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    const int c = joints_[k].robot_index;
    jacobian.block<3, 1>(0, c) = axes.col(k).cross(T.translation() - points.col(k));
    jacobian.block<3, 1>(3, c) = axes.col(k);
  }
  return T;
}

bool SerialChain::within_limits(const JointVector& q, double tolerance) const {
  for (const Joint& j : joints_)
    if (!(q[j.robot_index] >= j.lower - tolerance && q[j.robot_index] <= j.upper + tolerance)) return false;
  return true;
}

JointVector SerialChain::lower() const {
  JointVector v;
  for (const Joint& j : joints_) v[j.robot_index] = j.lower;
  return v;
}

JointVector SerialChain::upper() const {
  JointVector v;
  for (const Joint& j : joints_) v[j.robot_index] = j.upper;
  return v;
}

JointVector SerialChain::mid_range() const { return (lower() + upper()) / 2; }

PoseError pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  PoseError e;
  e.position = (a.translation() - b.translation()).norm();
  e.rotation = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  return e;
}

}  // namespace ara::kinematics
