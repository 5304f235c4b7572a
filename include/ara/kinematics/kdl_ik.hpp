#pragma once
// KDL's ChainIkSolverPos_NR_JL, as MoveIt's KDL plugin uses it: the baseline for our IK.
#include <memory>

#include "ara/kinematics/chain.hpp"

namespace ara::kinematics {

class KdlIk {
 public:
  /// `max_iterations` and `eps` as in KDL (eps is KDL's twist-norm tolerance).
  explicit KdlIk(const SerialChain& chain, int max_iterations = 100, double eps = 1e-6);
  ~KdlIk();
  KdlIk(const KdlIk&) = delete;
  KdlIk& operator=(const KdlIk&) = delete;
  /// One NR_JL call from `seed`; returns KDL's error code (>= 0 success) and writes `q`.
  int solve(const Eigen::Isometry3d& target, const JointVector& seed, JointVector& q) const;
  /// FK through KDL (to check it agrees with ours).
  Eigen::Isometry3d forward(const JointVector& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ara::kinematics
