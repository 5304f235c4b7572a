#pragma once
// Our inverse kinematics: damped least squares (Levenberg-Marquardt) on the geometric Jacobian,
// joint limits enforced by projection, restarted from seeded random joint vectors until the time
// budget runs out — TRAC-IK's recipe without its SQP half. Never throws inside a solve for
// reachable or unreachable targets; bad targets are InputError.
#include <cstdint>
#include <string>
#include <vector>

#include "ara/kinematics/chain.hpp"

namespace ara::kinematics {

struct IkParams {
  double tolerance = 1e-6;         // m and rad: an attempt converges below this
  double accept_tolerance = 1e-5;  // m and rad: what counts as solved
  double time_limit_ms = 5.0;      // per solve, over all attempts
  int max_iterations = 80;         // per attempt
  int max_attempts = 100000;       // per solve (the time limit usually ends it first)
  std::uint64_t seed = 1;          // restart seeds (each solve starts the sequence anew)
  /// Throws ParameterError naming the field.
  void validate() const;
};

enum class IkStatus { ok, unreachable };
const char* to_string(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::unreachable;
  JointVector q = JointVector::Zero();  // the solution, or the closest joint vector found
  Eigen::Isometry3d reached = Eigen::Isometry3d::Identity();  // FK(q)
  PoseError error;                      // between target and reached
  int attempts = 0;
  int iterations = 0;
  std::string reason;                   // for unreachable
};

class IkSolver {
 public:
  explicit IkSolver(SerialChain chain, IkParams params = {});
  /// A solution within limits, the first attempt starting at `seed` (so usually the nearest one),
  /// then restarts. Throws InputError for a non-finite target or seed.
  IkResult solve(const Eigen::Isometry3d& target, const JointVector& seed) const;
  /// All distinct solutions found within `time_limit_ms` (joint vectors more than 1e-3 rad apart),
  /// nearest to `seed` first. With `patience` > 0 it stops earlier, once a solution is known and
  /// `patience` restarts in a row found no new one (this arm has one or two solutions for most
  /// poses, all found within the first few dozen restarts).
  std::vector<JointVector> solve_all(const Eigen::Isometry3d& target, const JointVector& seed, double time_limit_ms = 40.0,
                                     int patience = 0) const;
  const SerialChain& chain() const { return chain_; }
  const IkParams& params() const { return params_; }

 private:
  // One damped-least-squares descent from q, until converged or stalled; updates q and error.
  void descend(const Eigen::Isometry3d& target, JointVector& q, PoseError& error, int& iterations) const;
  SerialChain chain_;
  IkParams params_;
  JointVector lower_, upper_;
};

}  // namespace ara::kinematics
