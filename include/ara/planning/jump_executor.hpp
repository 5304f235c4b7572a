#pragma once
// Executing an inch-worm jump: JumpSequence driven by real planning results (the landing choice,
// the follower's move) and by what the robot reports (magnets, motions, contact), which in
// simulation comes from an injectable outcome model. Records every transition with the magnet
// states, and every trajectory it commanded.
#include <cstdint>
#include <functional>
#include <Eigen/Core>  // EIGEN_PI: this header also compiles as C++17 (ros/)
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/kinematics/robot_model.hpp"
#include "ara/planning/collision.hpp"
#include "ara/planning/jump_planner.hpp"
#include "ara/planning/jump_sequence.hpp"
#include "ara/planning/landing.hpp"
#include "ara/core/params.hpp"

namespace ara::planning {

struct JumpExecutionParams {
  LandingParams landing;
  int max_retries = 2;
  double follower_clearance_m = 0.01;
  double follower_min_lift_m = 0.012;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, landing, "", "");
    ARA_PARAM(v, max_retries, "", "re-plans after failures (JumpSequence)");
    ARA_PARAM(v, follower_clearance_m, "m", "once lifted off, the follower's foot keeps this far from the surface it left (its plane moved this much towards it for the plan; the collision check itself has no margin): the arm, hanging from the landing foot, sags and lags its path, and foot A's body struck the floor in two of generated seeds 1-200 (docs/mission.md); less than follower_min_lift_m");
    ARA_PARAM(v, follower_min_lift_m, "m", "the follower's lift straight off the surface it leaves goes the stand-off, or as far as a joint limit lets it once it is this far up (more than follower_clearance_m): next to a limit of J4 the lift stopped 14-17 mm up and the candidate was refused (generated seeds 89 and 115, docs/mission.md)");
    ARA_PARAM(v, convenient, "rad", "P_conv: foot B lifted behind the robot (the paper's convenient pose), joints 1-6");
    ARA_PARAM(v, mobile, "", "T_footA_footB of the mobile configuration (m, rad)");
  }

  /// P_conv: foot B lifted behind the robot (the paper's convenient pose), rad.
  kinematics::JointVector convenient = (kinematics::JointVector() << -0.9, 0.0, -0.6, 0.5, 0.0, 0.0).finished();
  /// T_footA_footB of the mobile configuration: both soles on one plane, foot B 0.30 m behind foot
  /// A and turned half a turn (the arm folded over it). Foot B starts here; the follower (foot A)
  /// ends at the same relative place, T_footB_footA = mobile^-1, whose footprint must lie on the
  /// landing surface (a candidate whose follower cannot get there is rejected before the jump).
  Eigen::Isometry3d mobile = Eigen::Translation3d(-0.30, 0, 0) * Eigen::AngleAxisd(EIGEN_PI, Eigen::Vector3d::UnitZ());
  double footprint_length = 0.28;  // m, along the foot's x: must lie on the surface (centre and corners)
  double footprint_width = 0.24;   // m
  void validate() const;
};

/// The arm's angles of the mobile configuration: IK of params.mobile from P_conv. Throws InputError
/// when there is none (a robot model that cannot fold into it).
kinematics::JointVector mobile_configuration(const kinematics::RobotModel& robot, const JumpExecutionParams& params);

/// The follower's move, planned: foot A's path from the landing, starting at the arm's angles there.
struct FollowerPlan {
  bool planned = false;
  explicit operator bool() const { return planned; }
  std::string reason;                          // why not, when not planned
  std::vector<kinematics::JointVector> path;   // from q: foot A lifted off, then RRT-Connect to its place
  double lift_m = 0.0;                         // how far the lift goes (the stand-off, or less next to a joint limit)
  Eigen::Isometry3d place = Eigen::Isometry3d::Identity();  // T_footB_footA where it ends (params.mobile^-1)
};

/// Plans the follower with foot B standing at `T_footA_footB` in `environment`'s frame (foot A's, as
/// for execute_jump) and the arm at `q`: the landing as planned, or as measured once foot B is seated
/// (a guarded touch-down and a compliant seat leave it a few degrees from the plan). Foot A is lifted
/// straight off `standing_surface` by the stand-off (or as far as a joint limit lets it, at least
/// follower_min_lift_m), then planned in foot B's frame (the reversed
/// chain, checked densely) to its mobile-configuration place, which must lie on `landing_surface`.
/// Bounded and seeded: the same input gives the same path at any load. Never throws for a follower
/// that cannot be planned (the reason says why); InputError for a surface not in `environment`.
FollowerPlan plan_follower(const kinematics::RobotModel& robot, const std::vector<Mesh>& environment, const Eigen::Isometry3d& T_footA_footB,
                           const std::string& standing_surface, const std::string& landing_surface, const kinematics::JointVector& q,
                           const JumpExecutionParams& params, std::uint64_t seed);

/// What the robot reports while the executor waits in `phase` (the `visit`-th time, from 0): the
/// model returns `nominal` for success or a failure event (timeout, contact_not_confirmed, a
/// magnet's sensors disagreeing, a grip lost, a slip, power lost). The default model always returns `nominal`.
using OutcomeModel = std::function<JumpEvent(JumpPhase phase, int visit, JumpEvent nominal)>;

struct PhaseRecord {
  JumpPhase from, to;
  JumpEvent event;
  Magnet standing, landing;  // after the transition
  bool same_surface = false;
  int retries = 0;
  std::string note;          // what the executor did or learnt (the candidate chosen, a plan's failure)
};

struct TrajectorySegment {
  std::string name;       // to_convenient, to_target, approach, retreat, follower
  BaseFoot base = BaseFoot::a;  // the standing foot of this motion (its frame is the base)
  TimedTrajectory trajectory;
};

/// How a jump ended: jumped (done: mobile on the new surface), not_started (the mobile
/// configuration, its footprint or the move to P_conv ruled it out before anything moved: see
/// report), holding (gave up, held by a confirmed foot: no plan, a motion failed), fault_hold (a
/// magnet or the world failed: both magnets commanded touched).
enum class JumpExecutionStatus { jumped, not_started, holding, fault_hold };
const char* to_string(JumpExecutionStatus status);

struct JumpExecution {
  JumpExecutionStatus status = JumpExecutionStatus::not_started;
  explicit operator bool() const { return status == JumpExecutionStatus::jumped; }
  JumpState state;                          // final: done, holding or fault_hold (with the report), or mobile if it never started
  std::vector<PhaseRecord> log;             // every transition, in order
  std::vector<TrajectorySegment> segments;  // every motion commanded, in order
  LandingChoice landing;                    // the last landing choice made
  int landed = -1;                          // the candidate landed on (-1: none)
  Eigen::Isometry3d follower_target = Eigen::Isometry3d::Identity();  // T_footB_footA where the follower ends
  std::string report;                       // why it did not start, when it did not
};

/// Runs the jump from the mobile configuration (foot A standing at the origin of `environment`'s
/// frame on `standing_surface`) to one of `candidates` (T_footA_footB, preference order), then
/// the follower. Never throws for failures of the jump; InputError for bad input.
JumpExecution execute_jump(const kinematics::RobotModel& robot, const std::vector<Mesh>& environment, const std::string& standing_surface,
                           const std::vector<LandingCandidate>& candidates, const JumpExecutionParams& params,
                           const OutcomeModel& outcomes = {}, std::uint64_t seed = 1);

}  // namespace ara::planning
