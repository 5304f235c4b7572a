#include "ara/planning/landing.hpp"

#include <algorithm>
#include <chrono>
#include <numbers>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"
#include "ara/kinematics/ik.hpp"

namespace ara::planning {

using kinematics::JointVector;

const char* to_string(LandingStatus s) {
  switch (s) {
    case LandingStatus::chosen: return "chosen";
    case LandingStatus::not_tried: return "not_tried";
    case LandingStatus::excluded: return "excluded";
    case LandingStatus::unreachable: return "unreachable";
    case LandingStatus::joint_limit: return "joint_limit";
    case LandingStatus::blocked: return "blocked";
    case LandingStatus::no_path: return "no_path";
    case LandingStatus::timeout: return "timeout";
    case LandingStatus::not_accepted: return "not_accepted";
  }
  return "?";
}

bool rejected(LandingStatus s) { return s != LandingStatus::chosen && s != LandingStatus::not_tried; }

const char* to_string(LandingChoiceStatus s) {
  switch (s) {
    case LandingChoiceStatus::chosen: return "chosen";
    case LandingChoiceStatus::unreachable: return "unreachable";
    case LandingChoiceStatus::no_landing: return "no_landing";
  }
  return "?";
}

void LandingParams::validate() const {
  plan.validate();
  core::require_in_range("landing.screen_ik_attempts", screen_ik_attempts, 1, 100000000);
}

namespace {
// The same chain with every joint free over a full turn: what the pose would need without the limits.
kinematics::SerialChain without_limits(const kinematics::SerialChain& chain) {
  std::vector<kinematics::Joint> joints = chain.joints();
  for (auto& j : joints) j.lower = -std::numbers::pi, j.upper = std::numbers::pi;
  return {chain.base(), chain.tip(), joints, chain.tip_origin()};
}

// Why `pose` has no IK solution within the limits: the joints beyond their limits in the solution
// without limits that violates them least, or plainly unreachable.
LandingOutcome rejection(LandingStatus status, std::string reason) {
  LandingOutcome o;
  o.status = status;
  o.reason = std::move(reason);
  return o;
}

LandingOutcome why_unreachable(const kinematics::SerialChain& chain, const kinematics::IkParams& params, const Eigen::Isometry3d& pose,
                               const JointVector& seed, int attempts, int patience, const char* what) {
  const kinematics::IkSolver free_ik(without_limits(chain), params);
  const kinematics::IkSolutions all = free_ik.solve_all(pose, seed, attempts, patience);
  if (all.status == kinematics::IkStatus::timeout)
    return rejection(LandingStatus::timeout, fmt::format("timeout: the IK safety net stopped the search for the {}", what));
  const std::vector<JointVector>& free = all.solutions;
  if (free.empty()) return rejection(LandingStatus::unreachable, fmt::format("unreachable: no IK solution for the {}", what));
  const JointVector lo = chain.lower(), hi = chain.upper();
  auto violation = [&](const JointVector& q) { return ((lo - q).cwiseMax(0) + (q - hi).cwiseMax(0)).sum(); };
  const JointVector& q = *std::min_element(free.begin(), free.end(), [&](const auto& a, const auto& b) { return violation(a) < violation(b); });
  std::string out;
  for (int k = 0; k < kinematics::kDof; ++k)
    if (q[k] < lo[k] || q[k] > hi[k])
      out += fmt::format("{}J{} beyond its limit ({:.2f} rad, limits [{:.2f}, {:.2f}])", out.empty() ? "" : ", ", k + 1, q[k], lo[k], hi[k]);
  return rejection(LandingStatus::joint_limit, fmt::format("{} for the {}", out, what));
}

LandingStatus landing_status(JumpPlanStatus s) {
  switch (s) {
    case JumpPlanStatus::planned: return LandingStatus::chosen;
    case JumpPlanStatus::unreachable: return LandingStatus::unreachable;
    case JumpPlanStatus::invalid_input:  // the start is in collision or outside the limits
    case JumpPlanStatus::blocked: return LandingStatus::blocked;
    case JumpPlanStatus::no_path: return LandingStatus::no_path;
    case JumpPlanStatus::timeout: return LandingStatus::timeout;
  }
  return LandingStatus::no_path;
}
}  // namespace

std::optional<LandingOutcome> screen_landing(const kinematics::RobotModel& robot, const CollisionChecker& checker, const JointVector& start,
                                             const LandingCandidate& c, const ContactAllowance& allow, const LandingParams& p) {
  p.validate();
  if (!c.pose.matrix().allFinite()) throw core::InputError("landing: a candidate pose is not finite");
  if (!start.allFinite()) throw core::InputError("landing: the start joint vector is not finite");
  const kinematics::SerialChain& chain = chain_from(robot, checker.base());
  kinematics::IkParams ikp;
  ikp.max_attempts = p.screen_ik_attempts;
  ikp.timeout_ms = 1000 * p.plan.timeout_s;
  const kinematics::IkSolver ik(chain, ikp);
  const kinematics::IkSolutions found = ik.solve_all(c.pose, start, p.screen_ik_attempts, p.plan.ik_patience);
  if (found.status == kinematics::IkStatus::timeout)
    return rejection(LandingStatus::timeout, "timeout: the IK safety net stopped the search for the landing pose");
  const std::vector<JointVector>& landing = found.solutions;
  if (landing.empty()) return why_unreachable(chain, ikp, c.pose, start, p.screen_ik_attempts, p.plan.ik_patience, "landing pose");
  ContactAllowance at_contact = allow;
  at_contact.landing_surface = c.surface;
  CollisionReport first;
  bool free = false;
  for (const JointVector& q : landing) {
    const CollisionReport r = checker.check(q, at_contact);
    if (!r.collision) {
      free = true;
      break;
    }
    if (first.first.empty()) first = r;
  }
  if (!free) return rejection(LandingStatus::blocked, "blocked: " + first.first + " at the landing pose");
  const Eigen::Isometry3d standoff = c.pose * Eigen::Translation3d(0, 0, p.plan.standoff);
  const kinematics::IkResult above = ik.solve(standoff, landing.front());
  if (above.status == kinematics::IkStatus::timeout)
    return rejection(LandingStatus::timeout, "timeout: the IK safety net stopped the search for the stand-off");
  if (above.status != kinematics::IkStatus::ok)
    return why_unreachable(chain, ikp, standoff, landing.front(), p.screen_ik_attempts, p.plan.ik_patience, "stand-off");
  return std::nullopt;
}

LandingChoice plan_landing(const kinematics::RobotModel& robot, const CollisionChecker& checker, const JointVector& start,
                           const std::vector<LandingCandidate>& candidates, const ContactAllowance& allow, const LandingParams& p,
                           std::uint64_t seed, const LandingAcceptance& accept, const std::vector<std::string>& skip) {
  p.validate();
  if (candidates.empty()) throw core::InputError("landing: no candidate landing poses");
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (!candidates[i].pose.matrix().allFinite()) throw core::InputError(fmt::format("landing: candidate {} is not finite", i));
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto ms_since = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
  LandingChoice out;
  out.outcomes.resize(candidates.size());
  for (std::size_t i = 0; i < candidates.size() && !out; ++i) {
    const auto ti = Clock::now();
    LandingOutcome& o = out.outcomes[i];
    if (i < skip.size() && !skip[i].empty()) {
      o = rejection(LandingStatus::excluded, "excluded: " + skip[i]);
    } else if (const std::optional<LandingOutcome> screened = screen_landing(robot, checker, start, candidates[i], allow, p)) {
      o = *screened;
    } else {
      ContactAllowance a = allow;
      a.landing_surface = candidates[i].surface;
      JumpPlan plan = plan_jump(robot, checker, start, candidates[i].pose, a, p.plan, seed + i);
      std::string refused;
      if (!plan) {
        o = rejection(landing_status(plan.status), plan.reason);
      } else if (!plan.dense_valid) {
        o = rejection(LandingStatus::blocked, "blocked: the planned path fails the dense re-check");
      } else if (accept && !(refused = accept(i, plan)).empty()) {
        o = rejection(LandingStatus::not_accepted, refused);
      } else {
        o.status = LandingStatus::chosen;
        out.status = LandingChoiceStatus::chosen;
        out.chosen = static_cast<int>(i);
        out.plan = std::move(plan);
      }
    }
    o.ms = ms_since(ti);
  }
  if (!out) {
    const bool out_of_reach = std::all_of(out.outcomes.begin(), out.outcomes.end(), [](const LandingOutcome& o) {
      return o.status == LandingStatus::unreachable || o.status == LandingStatus::joint_limit;
    });
    out.status = out_of_reach ? LandingChoiceStatus::unreachable : LandingChoiceStatus::no_landing;
    out.reason = out_of_reach ? "unreachable: no candidate is within the arm's reach" : "no candidate can be landed on";
    for (std::size_t i = 0; i < candidates.size(); ++i) out.reason += fmt::format("; {}: {}", i, out.outcomes[i].reason);
  }
  out.total_ms = ms_since(t0);
  return out;
}

}  // namespace ara::planning
