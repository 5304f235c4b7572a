#include "ara/kinematics/kdl_ik.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

namespace ara::kinematics {
namespace {
KDL::Frame to_kdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}
}  // namespace

struct KdlIk::Impl {
  KDL::Chain chain;
  std::vector<int> robot_index;  // KDL joint k is robot joint robot_index[k]
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainIkSolverVel_pinv> vel;
  std::unique_ptr<KDL::ChainIkSolverPos_NR_JL> ik;
};

KdlIk::KdlIk(const SerialChain& chain, int max_iterations, double eps) : impl_(std::make_unique<Impl>()) {
  // Segment 0 carries O1; segment k the rotation about joint k's axis, then O_{k+1} (O_7 = tip).
  const auto& joints = chain.joints();
  impl_->chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(joints[0].origin)));
  KDL::JntArray lo(joints.size()), hi(joints.size());
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const Eigen::Vector3d& a = joints[k].axis;
    const Eigen::Isometry3d next = k + 1 < joints.size() ? joints[k + 1].origin : chain.tip_origin();
    impl_->chain.addSegment(KDL::Segment(KDL::Joint(joints[k].name, KDL::Vector::Zero(), KDL::Vector(a.x(), a.y(), a.z()), KDL::Joint::RotAxis), to_kdl(next)));
    lo(k) = joints[k].lower;
    hi(k) = joints[k].upper;
    impl_->robot_index.push_back(joints[k].robot_index);
  }
  impl_->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(impl_->chain);
  impl_->vel = std::make_unique<KDL::ChainIkSolverVel_pinv>(impl_->chain);
  impl_->ik = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(impl_->chain, lo, hi, *impl_->fk, *impl_->vel, max_iterations, eps);
}

KdlIk::~KdlIk() = default;

int KdlIk::solve(const Eigen::Isometry3d& target, const JointVector& seed, JointVector& q) const {
  const std::size_t n = impl_->robot_index.size();
  KDL::JntArray in(n), out(n);
  for (std::size_t k = 0; k < n; ++k) in(k) = seed[impl_->robot_index[k]];
  const int rc = impl_->ik->CartToJnt(in, to_kdl(target), out);
  for (std::size_t k = 0; k < n; ++k) q[impl_->robot_index[k]] = out(k);
  return rc;
}

Eigen::Isometry3d KdlIk::forward(const JointVector& q) const {
  const std::size_t n = impl_->robot_index.size();
  KDL::JntArray in(n);
  for (std::size_t k = 0; k < n; ++k) in(k) = q[impl_->robot_index[k]];
  KDL::Frame f;
  impl_->fk->JntToCart(in, f);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = f.M(r, c);
  T.translation() = Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
  return T;
}

}  // namespace ara::kinematics
