#include "ara/kinematics/ik.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/random.hpp"
#include "ara/core/validate.hpp"

namespace ara::kinematics {

void IkParams::validate() const {
  core::require_in_range("ik.tolerance", tolerance, 1e-12, 1e-2);
  core::require_in_range("ik.accept_tolerance", accept_tolerance, tolerance, 1.0);
  core::require_in_range("ik.max_iterations", max_iterations, 1, 1e6);
  core::require_in_range("ik.max_attempts", max_attempts, 1, 1e9);
  core::require_in_range("ik.timeout_ms", timeout_ms, 1e-3, 1e7);
}

const char* to_string(IkStatus s) {
  switch (s) {
    case IkStatus::ok: return "ok";
    case IkStatus::unreachable: return "unreachable";
    case IkStatus::timeout: return "timeout";
  }
  return "?";
}

namespace {
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Clock = std::chrono::steady_clock;

// Position error and rotation-vector error, base frame.
Vector6 twist_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& T) {
  Vector6 e;
  e.head<3>() = target.translation() - T.translation();
  const Eigen::AngleAxisd aa(target.linear() * T.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

// The safety net: true once `timeout_ms` has passed since construction.
class Deadline {
 public:
  explicit Deadline(double timeout_ms)
      : end_(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(timeout_ms))) {}
  bool passed() const { return Clock::now() > end_; }

 private:
  Clock::time_point end_;
};

}  // namespace

IkSolver::IkSolver(SerialChain chain, IkParams params)
    : chain_(std::move(chain)), params_(params), lower_(chain_.lower()), upper_(chain_.upper()) {
  params_.validate();
}

void IkSolver::descend(const Eigen::Isometry3d& target, JointVector& q, PoseError& error, int& iterations) const {
  Jacobian J;
  Eigen::Isometry3d T = chain_.forward(q, J);
  Vector6 e = twist_error(target, T);
  double cost = e.squaredNorm();
  double lambda = 1e-4;
  for (int it = 0; it < params_.max_iterations; ++it) {
    ++iterations;
    if (e.head<3>().norm() < params_.tolerance && e.tail<3>().norm() < params_.tolerance) {
      error = pose_error(target, T);
      return;
    }
    const Eigen::Matrix<double, kDof, kDof> JtJ = J.transpose() * J;
    const JointVector g = J.transpose() * e;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix<double, kDof, kDof> A = JtJ;
      A.diagonal().array() += lambda * (1.0 + JtJ.diagonal().array());
      JointVector dq = A.ldlt().solve(g);
      // Active set: a joint at a limit that the step pushes further out is frozen and the step
      // solved again for the others, instead of letting the projection eat the whole step.
      for (int pass = 0; pass < kDof; ++pass) {
        bool frozen = false;
        for (int k = 0; k < kDof; ++k) {
          const bool out_low = q[k] <= lower_[k] + 1e-12 && dq[k] < 0, out_high = q[k] >= upper_[k] - 1e-12 && dq[k] > 0;
          if ((out_low || out_high) && A(k, k) < 1e29) {
            A.row(k).setZero();
            A.col(k).setZero();
            A(k, k) = 1e30;  // dq[k] = 0
            frozen = true;
          }
        }
        if (!frozen) break;
        JointVector rhs = g;
        for (int k = 0; k < kDof; ++k)
          if (A(k, k) >= 1e29) rhs[k] = 0;
        dq = A.ldlt().solve(rhs);
      }
      const JointVector q_new = (q + dq).cwiseMax(lower_).cwiseMin(upper_);  // projection onto the limits
      Jacobian J_new;
      const Eigen::Isometry3d T_new = chain_.forward(q_new, J_new);
      const Vector6 e_new = twist_error(target, T_new);
      const double cost_new = e_new.squaredNorm();
      if (cost_new < cost) {
        q = q_new, J = J_new, T = T_new, e = e_new;
        if (cost - cost_new < 1e-14 * cost && cost_new > params_.tolerance * params_.tolerance) {
          cost = cost_new;
          error = pose_error(target, T);
          return;  // stalled (a limit, a local minimum, or just inside the acceptance tolerance)
        }
        cost = cost_new;
        lambda = std::max(lambda / 5.0, 1e-9);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  error = pose_error(target, T);
}

void IkSolver::check_input(const Eigen::Isometry3d& target, const JointVector& seed) const {
  if (!target.matrix().allFinite()) throw core::InputError("ik: the target pose is not finite");
  if (!seed.allFinite()) throw core::InputError("ik: the seed joint vector is not finite");
}

JointVector IkSolver::restart(std::uint64_t& rng_state) const {
  core::SplitMix64 rng{rng_state};
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = lower_[i] + rng.uniform() * (upper_[i] - lower_[i]);
  rng_state = rng.state;
  return q;
}

IkResult IkSolver::solve(const Eigen::Isometry3d& target, const JointVector& seed) const {
  check_input(target, seed);
  const Deadline deadline(params_.timeout_ms);
  std::uint64_t rng = params_.seed;
  IkResult best;
  double best_cost = std::numeric_limits<double>::infinity();
  bool timed_out = false;
  JointVector q = seed.cwiseMax(lower_).cwiseMin(upper_);
  for (int attempt = 0; attempt < params_.max_attempts; ++attempt) {
    if (attempt > 0) {
      if (deadline.passed()) {
        timed_out = true;
        break;
      }
      q = restart(rng);
    }
    PoseError err;
    descend(target, q, err, best.iterations);
    best.attempts = attempt + 1;
    const double cost = err.position + err.rotation;
    if (cost < best_cost) {
      best_cost = cost;
      best.q = q;
      best.error = err;
    }
    // An attempt that stalled just inside the acceptance tolerance counts too.
    if (err.position < params_.accept_tolerance && err.rotation < params_.accept_tolerance && chain_.within_limits(q)) {
      best.status = IkStatus::ok;
      best.q = q;
      best.error = err;
      break;
    }
  }
  best.reached = chain_.forward(best.q);
  if (best.status == IkStatus::ok) return best;
  best.status = timed_out ? IkStatus::timeout : IkStatus::unreachable;
  best.reason = timed_out ? fmt::format("timeout: the {:.0f} ms safety net stopped the search after {} of {} attempts", params_.timeout_ms,
                                        best.attempts, params_.max_attempts)
                          : fmt::format("no solution within limits after {} attempts", best.attempts);
  best.reason += fmt::format(": closest {:.2e} m, {:.2e} rad", best.error.position, best.error.rotation);
  return best;
}

IkSolutions IkSolver::solve_all(const Eigen::Isometry3d& target, const JointVector& seed, int max_attempts, int patience) const {
  check_input(target, seed);
  if (max_attempts < 1) throw core::InputError(fmt::format("ik: solve_all max_attempts {} is below 1", max_attempts));
  if (patience < 0) throw core::InputError(fmt::format("ik: solve_all patience {} is negative", patience));
  const Deadline deadline(params_.timeout_ms);
  std::uint64_t rng = params_.seed;
  IkSolutions out;
  JointVector q = seed.cwiseMax(lower_).cwiseMin(upper_);
  int since_new = 0;  // restarts in a row without a new solution
  bool timed_out = false;
  for (int attempt = 0; attempt < max_attempts; ++attempt) {
    if (patience > 0 && !out.solutions.empty() && since_new >= patience) break;
    if (attempt > 0) {
      if (deadline.passed()) {
        timed_out = true;
        break;
      }
      q = restart(rng);
    }
    ++since_new;
    out.attempts = attempt + 1;
    PoseError err;
    int iterations = 0;
    descend(target, q, err, iterations);
    if (err.position >= params_.accept_tolerance || err.rotation >= params_.accept_tolerance || !chain_.within_limits(q)) continue;
    const bool known = std::any_of(out.solutions.begin(), out.solutions.end(), [&](const JointVector& f) { return (f - q).norm() < 1e-3; });
    if (!known) {
      out.solutions.push_back(q);
      since_new = 0;
    }
  }
  std::sort(out.solutions.begin(), out.solutions.end(),
            [&](const JointVector& a, const JointVector& b) { return (a - seed).norm() < (b - seed).norm(); });
  out.status = timed_out ? IkStatus::timeout : out.solutions.empty() ? IkStatus::unreachable : IkStatus::ok;
  return out;
}

}  // namespace ara::kinematics
