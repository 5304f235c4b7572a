#include "ara/planning/jump_planner.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"
#include "ara/kinematics/ik.hpp"

namespace ara::planning {

using kinematics::JointVector;
namespace ob = ompl::base;
namespace og = ompl::geometric;

void JumpPlanParams::validate() const {
  core::require_non_negative("jump.standoff", standoff);
  core::require_in_range("jump.approach_steps", approach_steps, 1, 1000);
  core::require_in_range("jump.resolution", resolution, 1e-4, 0.5);
  core::require_in_range("jump.planning_resolution", planning_resolution, resolution, 0.5);
  core::require_positive("jump.time_budget_s", time_budget_s);
  core::require_positive("jump.ik_budget_ms", ik_budget_ms);
  core::require_in_range("jump.ik_patience", ik_patience, 1, 1000000);
  core::require_positive("jump.max_velocity", max_velocity);
  core::require_positive("jump.max_acceleration", max_acceleration);
  core::require_positive("jump.sample_period", sample_period);
}

std::vector<JointVector> straight_along_z(const kinematics::IkSolver& ik, const JointVector& q, const Eigen::Isometry3d& from, double distance,
                                          int steps) {
  std::vector<JointVector> path = {q};
  for (int k = 1; k <= steps; ++k) {
    const kinematics::IkResult r = ik.solve(from * Eigen::Translation3d(0, 0, distance * k / steps), path.back());
    if (r.status != kinematics::IkStatus::ok || (r.q - path.back()).cwiseAbs().maxCoeff() >= 0.2) return {};
    path.push_back(r.q);
  }
  return path;
}

bool dense_check(const CollisionChecker& checker, const std::vector<JointVector>& path, const ContactAllowance& allow, double resolution) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (checker.check(path[i], allow).collision) return false;
    if (i + 1 == path.size()) break;
    const JointVector d = path[i + 1] - path[i];
    const int n = static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() / resolution));
    for (int k = 1; k < n; ++k)
      if (checker.check(path[i] + d * (static_cast<double>(k) / n), allow).collision) return false;
  }
  return true;
}

TimedTrajectory time_parameterise(const std::vector<JointVector>& w, double v, double a, double dt) {
  TimedTrajectory out;
  double t0 = 0;
  if (w.empty()) return out;
  out.t.push_back(0);
  out.q.push_back(w.front());
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const JointVector d = w[i + 1] - w[i];
    const double D = d.cwiseAbs().maxCoeff();
    if (D <= 0) continue;
    // Trapezoid (or triangle) in the path parameter s in [0, D] for the joint that moves most.
    const bool tri = D < v * v / a;
    const double ta = tri ? std::sqrt(D / a) : v / a;
    const double vp = tri ? a * ta : v;
    const double T = tri ? 2 * ta : D / v + v / a;
    const int samples = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
    for (int k = 1; k <= samples; ++k) {
      const double tt = std::min(k * dt, T);  // the last sample is the segment's end
      double s;
      if (tt < ta) s = 0.5 * a * tt * tt;
      else if (tt > T - ta) s = D - 0.5 * a * (T - tt) * (T - tt);
      else s = 0.5 * a * ta * ta + vp * (tt - ta);
      out.t.push_back(t0 + tt);
      out.q.push_back(w[i] + d * (s / D));
    }
    t0 += T;
  }
  return out;
}

JumpPlan plan_jump(const kinematics::RobotModel& robot, const CollisionChecker& checker, const JointVector& start,
                   const Eigen::Isometry3d& target, const ContactAllowance& allow, const JumpPlanParams& p, std::uint64_t seed) {
  p.validate();
  if (!start.allFinite() || !target.matrix().allFinite()) throw core::InputError("plan_jump: start or target is not finite");
  const auto t_begin = std::chrono::steady_clock::now();
  auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count(); };
  JumpPlan plan;
  const kinematics::SerialChain& chain = chain_from(robot, checker.base());
  ContactAllowance in_air = allow;
  in_air.landing_surface.clear();  // the landing foot may touch its target only in the final approach
  auto finish = [&](const char* why) {
    plan.reason = why;
    plan.planning_ms = 1000 * elapsed_s();
    return plan;
  };
  if (!chain.within_limits(start, 1e-9) || checker.check(start, in_air).collision) return finish("the start configuration is in collision or outside the limits");

  // Goal states: IK solutions of the stand-off, each with a valid straight approach to contact.
  const Eigen::Isometry3d standoff = target * Eigen::Translation3d(0, 0, p.standoff);
  kinematics::IkParams ikp;
  ikp.seed = seed;
  const kinematics::IkSolver ik(chain, ikp);
  std::vector<JointVector> solutions = ik.solve_all(standoff, start, p.ik_budget_ms, p.ik_patience);
  if (p.baseline && solutions.size() > 1) solutions.resize(1);  // one IK goal, as a plain setup has
  std::vector<std::vector<JointVector>> approaches;
  std::vector<JointVector> goals;
  for (const JointVector& g : solutions) {
    if (checker.check(g, in_air).collision) continue;
    const std::vector<JointVector> approach = straight_along_z(ik, g, standoff, -p.standoff, p.approach_steps);
    if (approach.empty() || !dense_check(checker, approach, allow, p.resolution)) continue;
    goals.push_back(g);
    approaches.push_back(approach);
  }
  plan.goal_candidates = static_cast<int>(goals.size());
  if (goals.empty())
    return finish(solutions.empty() ? "unreachable: no IK solution for the stand-off above the target"
                                    : "blocked: no collision-free stand-off with a straight approach to the target");

  // RRT-Connect in joint space.
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto space = std::make_shared<ob::RealVectorStateSpace>(kinematics::kDof);
  ob::RealVectorBounds bounds(kinematics::kDof);
  for (int k = 0; k < kinematics::kDof; ++k) bounds.setLow(k, chain.lower()[k]), bounds.setHigh(k, chain.upper()[k]);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  auto to_q = [](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return JointVector(Eigen::Map<const JointVector>(v));
  };
  ss.setStateValidityChecker([&](const ob::State* s) { return !checker.check(to_q(s), in_air).collision; });
  // Ours plans with edges checked every planning_resolution and re-checks the result every
  // `resolution` (0.005 rad) after smoothing, falling back to a fine-resolution plan if that fails;
  // the baseline keeps OMPL's default (1 % of the space's extent, about 0.065 rad on this arm).
  if (!p.baseline) space->setLongestValidSegmentFraction(p.planning_resolution / space->getMaximumExtent());
  ob::ScopedState<> s0(space);
  for (int k = 0; k < kinematics::kDof; ++k) s0[k] = start[k];
  ss.setStartState(s0);
  auto goal_states = std::make_shared<ob::GoalStates>(ss.getSpaceInformation());
  for (const auto& g : goals) {
    ob::ScopedState<> gs(space);
    for (int k = 0; k < kinematics::kDof; ++k) gs[k] = g[k];
    goal_states->addState(gs);
  }
  ss.setGoal(goal_states);
  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  ss.setup();
  const ob::PlannerStatus status = ss.solve(std::max(0.01, p.time_budget_s - elapsed_s()));
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return finish("no path within the time budget (RRT-Connect)");
  og::PathGeometric raw = ss.getSolutionPath();
  auto to_waypoints = [&](const og::PathGeometric& path) {
    std::vector<JointVector> w;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) w.push_back(to_q(path.getState(i)));
    return w;
  };
  std::vector<JointVector> waypoints = to_waypoints(raw);
  bool in_air_valid = dense_check(checker, waypoints, in_air, p.resolution);
  if (!p.baseline && !in_air_valid && p.planning_resolution > p.resolution) {
    // The coarse edge checks missed a thin contact: plan again at the fine resolution.
    space->setLongestValidSegmentFraction(p.resolution / space->getMaximumExtent());
    ss.clear();
    ss.setup();
    if (ss.solve(std::max(0.01, p.time_budget_s - elapsed_s())) != ob::PlannerStatus::EXACT_SOLUTION)
      return finish("no path within the time budget (RRT-Connect)");
    raw = ss.getSolutionPath();
    waypoints = to_waypoints(raw);
    in_air_valid = dense_check(checker, waypoints, in_air, p.resolution);
  }
  if (p.smooth && !p.baseline) {
    og::PathGeometric simplified = raw;
    og::PathSimplifier simplifier(ss.getSpaceInformation());
    simplifier.shortcutPath(simplified, 0, 0, 0.33, 0.005);
    simplifier.reduceVertices(simplified);
    simplifier.smoothBSpline(simplified, 3);
    const std::vector<JointVector> smooth = to_waypoints(simplified);
    // Keep the smoothed path only if it survives the dense re-check; else the raw one.
    if (dense_check(checker, smooth, in_air, p.resolution)) {
      waypoints = smooth;
      in_air_valid = true;
    }
  }
  // Which goal did it reach: append that goal's approach.
  std::size_t best = 0;
  for (std::size_t i = 1; i < goals.size(); ++i)
    if ((goals[i] - waypoints.back()).norm() < (goals[best] - waypoints.back()).norm()) best = i;
  plan.standoff_index = waypoints.size() - 1;
  for (std::size_t k = 1; k < approaches[best].size(); ++k) waypoints.push_back(approaches[best][k]);
  plan.waypoints = waypoints;
  plan.dense_valid = in_air_valid;
  for (std::size_t i = 1; i < waypoints.size(); ++i) plan.length_rad += (waypoints[i] - waypoints[i - 1]).norm();
  plan.trajectory = time_parameterise(waypoints, p.max_velocity, p.max_acceleration, p.sample_period);
  plan.ok = true;
  plan.planning_ms = 1000 * elapsed_s();
  return plan;
}

}  // namespace ara::planning
