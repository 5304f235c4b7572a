#pragma once
// Our inverse kinematics: damped least squares (Levenberg-Marquardt) on the geometric Jacobian,
// joint limits enforced by projection, restarted from seeded random joint vectors — TRAC-IK's recipe
// without its SQP half. The search is bounded by a count of attempts, so the same target and seed
// give the same answer on any machine at any load; a wall-clock timeout is only an outer safety net
// with its own status. Never throws inside a solve for reachable or unreachable targets; bad
// targets are InputError.
#include <cstdint>
#include <string>
#include <vector>

#include "ara/kinematics/chain.hpp"
#include "ara/core/params.hpp"

namespace ara::kinematics {

struct IkParams {
  double tolerance = 1e-6;
  double accept_tolerance = 1e-5;
  int max_iterations = 80;
  int max_attempts = 500;
  double timeout_ms = 1000.0;
  std::uint64_t seed = 1;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, tolerance, "m, rad", "an attempt converges below this");
    ARA_PARAM(v, accept_tolerance, "m, rad", "what counts as solved");
    ARA_PARAM(v, max_iterations, "", "per attempt");
    ARA_PARAM(v, max_attempts, "", "per solve: the descent from the seed, then seeded restarts; bounds the search");
    ARA_PARAM(v, timeout_ms, "ms", "safety net only: a solve still running after this stops with status timeout");
    ARA_PARAM(v, seed, "", "restart seeds (each solve starts the sequence anew)");
  }

  /// Throws ParameterError naming the field.
  void validate() const;
};

enum class IkStatus {
  ok,           // a solution within the limits and the acceptance tolerance
  unreachable,  // none after every attempt: the result holds the closest one found
  timeout,      // the safety net stopped the search before its attempts were done
};
const char* to_string(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::unreachable;
  JointVector q = JointVector::Zero();  // the solution, or the closest joint vector found
  Eigen::Isometry3d reached = Eigen::Isometry3d::Identity();  // FK(q)
  PoseError error;                      // between target and reached
  int attempts = 0;
  int iterations = 0;
  std::string reason;                   // for unreachable and timeout
};

struct IkSolutions {
  IkStatus status = IkStatus::unreachable;  // ok when at least one solution was found
  std::vector<JointVector> solutions;       // distinct (more than 1e-3 rad apart), nearest to the seed first
  int attempts = 0;
};

class IkSolver {
 public:
  explicit IkSolver(SerialChain chain, IkParams params = {});
  /// A solution within limits, the first attempt starting at `seed` (so usually the nearest one),
  /// then restarts. Throws InputError for a non-finite target or seed.
  IkResult solve(const Eigen::Isometry3d& target, const JointVector& seed) const;
  /// All distinct solutions found in `max_attempts` attempts (the first from `seed`), nearest to
  /// `seed` first. With `patience` > 0 it stops earlier, once a solution is known and `patience`
  /// restarts in a row found no new one (this arm has one or two solutions for most poses, all
  /// found within the first few dozen restarts). Status timeout when the safety net fired.
  IkSolutions solve_all(const Eigen::Isometry3d& target, const JointVector& seed, int max_attempts, int patience = 0) const;
  const SerialChain& chain() const { return chain_; }
  const IkParams& params() const { return params_; }

 private:
  void check_input(const Eigen::Isometry3d& target, const JointVector& seed) const;
  // A uniformly drawn joint vector within the limits from the generator state, which it advances.
  JointVector restart(std::uint64_t& rng_state) const;
  // One damped-least-squares descent from q, until converged or stalled; updates q and error.
  void descend(const Eigen::Isometry3d& target, JointVector& q, PoseError& error, int& iterations) const;
  SerialChain chain_;
  IkParams params_;
  JointVector lower_, upper_;
};

}  // namespace ara::kinematics
