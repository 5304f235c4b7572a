#pragma once
// Planning the landing foot's motion for an inch-worm jump: goal states from IK of a stand-off
// above the landing pose, RRT-Connect (OMPL) in joint space with FCL validity checking, shortcut
// and smoothing with every state re-checked densely, a straight approach along the target's
// normal, and a time parameterisation within the joint limits that starts and ends at rest. Every
// search is bounded by counts and seeded (IK attempts, RRT-Connect iterations, OMPL's samplers and
// simplifier): the same query and seed give the same plan at any load. A wall-clock timeout is only
// an outer safety net, reported as its own status.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/kinematics/robot_model.hpp"
#include "ara/planning/collision.hpp"
#include "ara/core/params.hpp"

namespace ara::kinematics {
class IkSolver;
}

namespace ara::planning {

/// Which planner: ours, or the baselines it is measured against.
enum class JumpPlanner {
  ours,               // several IK goals, coarse edge checks with a dense re-check, shortcut and B-spline smoothing
  plain,              // plain OMPL RRT-Connect: its default resolution, one IK goal, no post-processing
  plain_simplify_max  // the same, then OMPL's PathSimplifier::simplifyMax (MoveIt's default post-processing)
};
const char* to_string(JumpPlanner planner);

struct JumpPlanParams {
  double standoff = 0.02;
  int approach_steps = 10;
  double resolution = 0.005;
  double planning_resolution = 0.02;
  int ik_attempts = 300;
  int ik_patience = 50;
  int max_planner_iterations = 20000;
  double timeout_s = 10.0;
  double max_velocity = 0.5;
  double max_acceleration = 1.0;
  double sample_period = 0.01;
  JumpPlanner planner = JumpPlanner::ours;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, standoff, "m", "along the target's normal, where the approach starts");
    ARA_PARAM(v, approach_steps, "", "IK poses along the approach");
    ARA_PARAM(v, resolution, "rad", "largest joint step between checked states (dense check)");
    ARA_PARAM(v, planning_resolution, "rad", "edge checks while planning; the result is re-checked at `resolution`");
    ARA_PARAM(v, ik_attempts, "", "IK attempts for the goal solutions (several distinct ones), at most");
    ARA_PARAM(v, ik_patience, "", "IK restarts in a row without a new goal solution before it stops early");
    ARA_PARAM(v, max_planner_iterations, "", "RRT-Connect's bound per solve (its termination-condition checks)");
    ARA_PARAM(v, timeout_s, "s", "safety net only: planning still running after this stops with status timeout");
    ARA_PARAM(v, max_velocity, "rad/s", "every joint");
    ARA_PARAM(v, max_acceleration, "rad/s^2", "every joint");
    ARA_PARAM(v, sample_period, "s", "of the returned trajectory");
  }

  void validate() const;
};

enum class JumpPlanStatus {
  planned,        // a path to contact (see dense_valid for the 0.005 rad re-check)
  invalid_input,  // the start configuration is in collision or outside the joint limits
  unreachable,    // no IK solution for the stand-off above the target
  blocked,        // IK solutions, but no collision-free stand-off with a straight approach
  no_path,        // RRT-Connect found no path within its iterations
  timeout,        // the safety net stopped IK or planning
};
const char* to_string(JumpPlanStatus status);

struct TimedTrajectory {
  std::vector<double> t;                     // s
  std::vector<kinematics::JointVector> q;    // rad
};

struct JumpPlan {
  JumpPlanStatus status = JumpPlanStatus::no_path;
  std::string reason;                             // when not planned
  explicit operator bool() const { return status == JumpPlanStatus::planned; }
  std::vector<kinematics::JointVector> waypoints; // start ... stand-off, then the approach to contact
  std::size_t standoff_index = 0;                 // waypoints[standoff_index] is the stand-off, where the approach begins
  TimedTrajectory trajectory;
  int goal_candidates = 0;                        // IK solutions of the stand-off that are valid with a valid approach
  double planning_ms = 0.0;                       // everything: IK, planning, smoothing, re-check, timing
  double length_rad = 0.0;                        // joint-space length of the waypoints
  bool dense_valid = false;                       // every state 0.005 rad apart along the path is collision-free
};

/// Plans the moving foot (the one that is not the checker's base: foot B on the chain A to B, or
/// foot A on the reversed chain) from `start` to land at `target` (T_base_foot, z = the target
/// surface's outward normal). Never throws for unreachable or blocked targets (the status and the
/// reason say why); throws InputError for non-finite input.
JumpPlan plan_jump(const kinematics::RobotModel& robot, const CollisionChecker& checker, const kinematics::JointVector& start,
                   const Eigen::Isometry3d& target, const ContactAllowance& allow, const JumpPlanParams& params, std::uint64_t seed);

/// The IK path that moves the tip straight along the z axis of `from` (its pose at `q`) by
/// `distance` (m) in `steps` equal steps, each solve seeded from the last; starts with `q`. Empty
/// when a solve fails or a joint moves 0.2 rad or more in one step. Not collision-checked.
std::vector<kinematics::JointVector> straight_along_z(const kinematics::IkSolver& ik, const kinematics::JointVector& q,
                                                      const Eigen::Isometry3d& from, double distance, int steps);
/// The same path as far as it goes: up to the last step before a solve fails or a joint would move
/// 0.2 rad or more (a joint limit on the way, or another branch of the IK); at least {q}.
std::vector<kinematics::JointVector> straight_along_z_until_blocked(const kinematics::IkSolver& ik, const kinematics::JointVector& q,
                                                                    const Eigen::Isometry3d& from, double distance, int steps);

/// True when every state at most `resolution` apart (max joint step) on the polyline is collision-free.
bool dense_check(const CollisionChecker& checker, const std::vector<kinematics::JointVector>& path, const ContactAllowance& allow,
                 double resolution);

/// Rest-to-rest trapezoidal profile on each segment (all joints synchronised), within the limits.
TimedTrajectory time_parameterise(const std::vector<kinematics::JointVector>& waypoints, double max_velocity, double max_acceleration,
                                  double sample_period);

}  // namespace ara::planning
