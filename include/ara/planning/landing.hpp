#pragma once
// Choosing where to land: several candidate landing poses (perception's footholds, in preference
// order) are screened cheaply for reachability (IK of the landing pose and its stand-off, the landing
// configuration collision-free) and planned in order; the first one planned is the choice. Every
// candidate comes back with its status and, when rejected, the reason.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/kinematics/robot_model.hpp"
#include "ara/planning/collision.hpp"
#include "ara/planning/jump_planner.hpp"
#include "ara/core/params.hpp"

namespace ara::planning {

struct LandingCandidate {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_base_foot at contact, z = the surface's outward normal
  std::string surface;  // the mesh it lies on: the landing foot may touch it in the final approach
};

/// One candidate's outcome: chosen, not tried (an earlier one was chosen), or why it was rejected.
enum class LandingStatus {
  chosen,
  not_tried,
  excluded,      // the caller marked it not to try (e.g. contact failed there before)
  unreachable,   // no IK solution for the landing pose or its stand-off, even without the joint limits
  joint_limit,   // reachable only with a joint beyond its limit (the reason names it)
  blocked,       // every landing configuration, the stand-off or the planned path is in collision
  no_path,       // RRT-Connect found no path within its iterations
  timeout,       // a safety net stopped IK or planning
  not_accepted,  // planned, but the caller's further test (the follower) rejected it
};
const char* to_string(LandingStatus status);
/// True for the statuses that reject a candidate.
bool rejected(LandingStatus status);

struct LandingOutcome {
  LandingStatus status = LandingStatus::not_tried;
  std::string reason;  // why it was rejected ("unreachable: ...", "J2 beyond its limit ...", "blocked: ...", "no path ...")
  double ms = 0.0;     // screening and planning it took
};

/// The choice: a candidate chosen, or none because every candidate is out of the arm's reach
/// (unreachable or beyond a joint limit, so no re-plan can help), or none for other reasons.
enum class LandingChoiceStatus { chosen, unreachable, no_landing };
const char* to_string(LandingChoiceStatus status);

struct LandingChoice {
  LandingChoiceStatus status = LandingChoiceStatus::no_landing;
  explicit operator bool() const { return status == LandingChoiceStatus::chosen; }
  int chosen = -1;                       // index into the candidates, -1 when none
  JumpPlan plan;                         // of the chosen candidate
  std::vector<LandingOutcome> outcomes;  // one per candidate, in their order
  std::string reason;                    // when none: every candidate's reason
  double total_ms = 0.0;
};

struct LandingParams {
  JumpPlanParams plan;
  int screen_ik_attempts = 100;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, plan, "", "for each candidate that passes the screen");
    ARA_PARAM(v, screen_ik_attempts, "", "IK attempts of each screening solve (landing pose, stand-off)");
  }

  void validate() const;
};

/// The screen alone: nothing when the candidate may be reachable, else its rejection (no IK solution
/// within the joint limits, naming the joint beyond its limit when the pose is reachable without
/// them; every landing configuration in collision). The landing foot is the one that is not the
/// checker's base.
std::optional<LandingOutcome> screen_landing(const kinematics::RobotModel& robot, const CollisionChecker& checker, const kinematics::JointVector& start,
                           const LandingCandidate& candidate, const ContactAllowance& allow, const LandingParams& params);

/// A further test of a planned candidate (e.g. that the follower can follow from there): an empty
/// string accepts it, anything else is the reason it is rejected.
using LandingAcceptance = std::function<std::string(std::size_t index, const JumpPlan& plan)>;

/// Screens and plans the candidates in order (`allow.landing_surface` is taken from each candidate)
/// until one is planned (and accepted, when `accept` is given); `skip` marks candidates not to try
/// (rejected with the reason "excluded"). Throws InputError for an empty list or a non-finite pose.
LandingChoice plan_landing(const kinematics::RobotModel& robot, const CollisionChecker& checker, const kinematics::JointVector& start,
                           const std::vector<LandingCandidate>& candidates, const ContactAllowance& allow, const LandingParams& params,
                           std::uint64_t seed, const LandingAcceptance& accept = {}, const std::vector<std::string>& skip = {});

}  // namespace ara::planning
