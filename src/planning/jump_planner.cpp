#include "ara/planning/jump_planner.hpp"

#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ara/core/error.hpp"
#include "ara/core/random.hpp"
#include "ara/core/validate.hpp"
#include "ara/kinematics/ik.hpp"

namespace ara::planning {

using kinematics::JointVector;
namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* to_string(JumpPlanner p) {
  switch (p) {
    case JumpPlanner::ours: return "ours";
    case JumpPlanner::plain: return "plain";
    case JumpPlanner::plain_simplify_max: return "plain_simplify_max";
  }
  return "?";
}

const char* to_string(JumpPlanStatus s) {
  switch (s) {
    case JumpPlanStatus::planned: return "planned";
    case JumpPlanStatus::invalid_input: return "invalid_input";
    case JumpPlanStatus::unreachable: return "unreachable";
    case JumpPlanStatus::blocked: return "blocked";
    case JumpPlanStatus::no_path: return "no_path";
    case JumpPlanStatus::timeout: return "timeout";
  }
  return "?";
}

void JumpPlanParams::validate() const {
  core::require_non_negative("jump.standoff", standoff);
  core::require_in_range("jump.approach_steps", approach_steps, 1, 1000);
  core::require_in_range("jump.resolution", resolution, 1e-4, 0.5);
  core::require_in_range("jump.planning_resolution", planning_resolution, resolution, 0.5);
  core::require_in_range("jump.ik_attempts", ik_attempts, 1, 100000000);
  core::require_in_range("jump.ik_patience", ik_patience, 1, 1000000);
  core::require_in_range("jump.max_planner_iterations", max_planner_iterations, 1, 1000000000);
  core::require_positive("jump.timeout_s", timeout_s);
  core::require_positive("jump.max_velocity", max_velocity);
  core::require_positive("jump.max_acceleration", max_acceleration);
  core::require_positive("jump.sample_period", sample_period);
}

std::vector<JointVector> straight_along_z_until_blocked(const kinematics::IkSolver& ik, const JointVector& q, const Eigen::Isometry3d& from,
                                                        double distance, int steps) {
  std::vector<JointVector> path = {q};
  for (int k = 1; k <= steps; ++k) {
    const kinematics::IkResult r = ik.solve(from * Eigen::Translation3d(0, 0, distance * k / steps), path.back());
    if (r.status != kinematics::IkStatus::ok || (r.q - path.back()).cwiseAbs().maxCoeff() >= 0.2) break;
    path.push_back(r.q);
  }
  return path;
}

std::vector<JointVector> straight_along_z(const kinematics::IkSolver& ik, const JointVector& q, const Eigen::Isometry3d& from, double distance,
                                          int steps) {
  std::vector<JointVector> path = straight_along_z_until_blocked(ik, q, from, distance, steps);
  if (path.size() != static_cast<std::size_t>(steps) + 1) return {};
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

namespace {
// OMPL's planners, samplers and simplifier each draw from an RNG seeded from one process-wide
// sequence, so a plan would depend on every plan made before it in the process; these take the
// query's seed instead.
std::uint_fast32_t ompl_seed(std::uint64_t seed, std::uint64_t stream) {
  return static_cast<std::uint_fast32_t>(core::mix64(core::mix64(seed) + stream) & 0xFFFFFFFFu);
}
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) { rng_.setLocalSeed(seed); }
};
class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTConnect(si) { rng_.setLocalSeed(seed); }
};
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::PathSimplifier(si) { rng_.setLocalSeed(seed); }
};

// The planner's bound: stops RRT-Connect after `iterations` checks of the condition (a count, the
// same at any load), or at the wall-clock safety net, which it records.
class SearchBound {
 public:
  SearchBound(int iterations, std::chrono::steady_clock::time_point deadline) : iterations_(iterations), deadline_(deadline) {}
  ob::PlannerTerminationCondition condition() {
    count_ = 0;
    return ob::PlannerTerminationCondition([this] {
      if (++count_ > iterations_) return true;
      if (std::chrono::steady_clock::now() > deadline_) timed_out_ = true;
      return timed_out_;
    });
  }
  bool timed_out() const { return timed_out_; }

 private:
  int iterations_;
  std::chrono::steady_clock::time_point deadline_;
  int count_ = 0;
  bool timed_out_ = false;
};
}  // namespace

JumpPlan plan_jump(const kinematics::RobotModel& robot, const CollisionChecker& checker, const JointVector& start,
                   const Eigen::Isometry3d& target, const ContactAllowance& allow, const JumpPlanParams& p, std::uint64_t seed) {
  p.validate();
  if (!start.allFinite() || !target.matrix().allFinite()) throw core::InputError("plan_jump: start or target is not finite");
  using Clock = std::chrono::steady_clock;
  const auto t_begin = Clock::now();
  const auto deadline = t_begin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(p.timeout_s));
  JumpPlan plan;
  const kinematics::SerialChain& chain = chain_from(robot, checker.base());
  ContactAllowance in_air = allow;
  in_air.landing_surface.clear();  // the landing foot may touch its target only in the final approach
  auto finish = [&](JumpPlanStatus status, std::string why) {
    plan.status = status;
    plan.reason = std::move(why);
    plan.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count();
    return plan;
  };
  if (!chain.within_limits(start, 1e-9) || checker.check(start, in_air).collision)
    return finish(JumpPlanStatus::invalid_input, "the start configuration is in collision or outside the limits");

  // Goal states: IK solutions of the stand-off, each with a valid straight approach to contact.
  const Eigen::Isometry3d standoff = target * Eigen::Translation3d(0, 0, p.standoff);
  kinematics::IkParams ikp;
  ikp.seed = seed;
  ikp.timeout_ms = 1000 * p.timeout_s;
  const kinematics::IkSolver ik(chain, ikp);
  const kinematics::IkSolutions ik_goals = ik.solve_all(standoff, start, p.ik_attempts, p.ik_patience);
  if (ik_goals.status == kinematics::IkStatus::timeout)
    return finish(JumpPlanStatus::timeout, fmt::format("timeout: the {:.1f} s safety net stopped IK of the stand-off", p.timeout_s));
  std::vector<JointVector> solutions = ik_goals.solutions;
  const bool plain = p.planner != JumpPlanner::ours;
  if (plain && solutions.size() > 1) solutions.resize(1);  // one IK goal, as a plain setup has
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
    return solutions.empty() ? finish(JumpPlanStatus::unreachable, "unreachable: no IK solution for the stand-off above the target")
                             : finish(JumpPlanStatus::blocked, "blocked: no collision-free stand-off with a straight approach to the target");

  // RRT-Connect in joint space.
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto space = std::make_shared<ob::RealVectorStateSpace>(kinematics::kDof);
  ob::RealVectorBounds bounds(kinematics::kDof);
  for (int k = 0; k < kinematics::kDof; ++k) bounds.setLow(k, chain.lower()[k]), bounds.setHigh(k, chain.upper()[k]);
  space->setBounds(bounds);
  space->setStateSamplerAllocator([seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, ompl_seed(seed, 1)); });
  og::SimpleSetup ss(space);
  auto to_q = [](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return JointVector(Eigen::Map<const JointVector>(v));
  };
  ss.setStateValidityChecker([&](const ob::State* s) { return !checker.check(to_q(s), in_air).collision; });
  // Ours plans with edges checked every planning_resolution and re-checks the result every
  // `resolution` (0.005 rad) after smoothing, falling back to a fine-resolution plan if that fails;
  // the baselines keep OMPL's default (1 % of the space's extent, about 0.065 rad on this arm).
  if (!plain) space->setLongestValidSegmentFraction(p.planning_resolution / space->getMaximumExtent());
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
  ss.setPlanner(std::make_shared<SeededRRTConnect>(ss.getSpaceInformation(), ompl_seed(seed, 2)));
  ss.setup();
  SearchBound bound(p.max_planner_iterations, deadline);
  auto solve = [&]() -> std::optional<JumpPlan> {
    if (ss.solve(bound.condition()) == ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
    if (bound.timed_out()) return finish(JumpPlanStatus::timeout, fmt::format("timeout: the {:.1f} s safety net stopped RRT-Connect", p.timeout_s));
    return finish(JumpPlanStatus::no_path, fmt::format("no path: RRT-Connect found none in {} iterations", p.max_planner_iterations));
  };
  if (auto failed = solve()) return *failed;
  og::PathGeometric raw = ss.getSolutionPath();
  auto to_waypoints = [&](const og::PathGeometric& path) {
    std::vector<JointVector> w;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) w.push_back(to_q(path.getState(i)));
    return w;
  };
  std::vector<JointVector> waypoints = to_waypoints(raw);
  bool in_air_valid = dense_check(checker, waypoints, in_air, p.resolution);
  if (!plain && !in_air_valid && p.planning_resolution > p.resolution) {
    // The coarse edge checks missed a thin contact: plan again at the fine resolution.
    space->setLongestValidSegmentFraction(p.resolution / space->getMaximumExtent());
    ss.clear();
    ss.setup();
    if (auto failed = solve()) return *failed;
    raw = ss.getSolutionPath();
    waypoints = to_waypoints(raw);
    in_air_valid = dense_check(checker, waypoints, in_air, p.resolution);
  }
  SeededSimplifier simplifier(ss.getSpaceInformation(), ompl_seed(seed, 3));
  if (p.planner == JumpPlanner::ours) {
    og::PathGeometric simplified = raw;
    simplifier.shortcutPath(simplified, 0, 0, 0.33, 0.005);
    simplifier.reduceVertices(simplified);
    simplifier.smoothBSpline(simplified, 3);
    const std::vector<JointVector> smooth = to_waypoints(simplified);
    // Keep the smoothed path only if it survives the dense re-check; else the raw one.
    if (dense_check(checker, smooth, in_air, p.resolution)) {
      waypoints = smooth;
      in_air_valid = true;
    }
  } else if (p.planner == JumpPlanner::plain_simplify_max) {
    simplifier.simplifyMax(raw);  // checked at OMPL's resolution only, as a MoveIt user gets it
    waypoints = to_waypoints(raw);
    in_air_valid = dense_check(checker, waypoints, in_air, p.resolution);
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
  return finish(JumpPlanStatus::planned, "");
}

}  // namespace ara::planning
