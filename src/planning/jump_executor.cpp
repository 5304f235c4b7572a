#include "ara/planning/jump_executor.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"
#include "ara/kinematics/ik.hpp"

namespace ara::planning {

using kinematics::JointVector;

void JumpExecutionParams::validate() const {
  landing.validate();
  core::require_in_range("jump_execution.max_retries", max_retries, 0, 100);
  core::require_non_negative("jump_execution.follower_clearance_m", follower_clearance_m);
  if (follower_clearance_m >= follower_min_lift_m || follower_min_lift_m > landing.plan.standoff)
    throw core::ParameterError(fmt::format("jump_execution: follower_clearance_m ({}) < follower_min_lift_m ({}) <= landing.plan.standoff ({}) must hold: the lifted foot starts there",
                                           follower_clearance_m, follower_min_lift_m, landing.plan.standoff));
  if (!convenient.allFinite()) throw core::ParameterError("jump_execution.convenient is not finite");
  if (!mobile.matrix().allFinite()) throw core::ParameterError("jump_execution.mobile is not finite");
  core::require_positive("jump_execution.footprint_length", footprint_length);
  core::require_positive("jump_execution.footprint_width", footprint_width);
}

namespace {
// True when p lies on the mesh's surface (within tol of one of its triangles).
bool on_surface(const Mesh& m, const Eigen::Vector3d& p, double tol) {
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    const Eigen::Vector3d u = n.normalized();
    if (std::abs(u.dot(p - a)) > tol) continue;
    const Eigen::Vector3d q = p - u * u.dot(p - a);  // in the triangle's plane: inside all three edges?
    const bool inside = (b - a).cross(q - a).dot(n) >= -tol * n.norm() && (c - b).cross(q - b).dot(n) >= -tol * n.norm() &&
                        (a - c).cross(q - c).dot(n) >= -tol * n.norm();
    if (inside) return true;
  }
  return false;
}

// How far a lift path of straight_along_z's steps goes along its normal (m).
double lifted_by(const std::vector<JointVector>& path, const JumpPlanParams& p) {
  return p.standoff * static_cast<double>(path.size() - 1) / p.approach_steps;
}

// The moving foot straight up from its surface along its own z (the surface normal) by the
// stand-off, IK seeded step by step; empty when IK fails or a joint jumps before min_lift, or it
// collides (the foot may touch the surface it leaves: allow.landing_surface). A lift that a joint
// limit stops on the way is taken once it is min_lift up (min_lift = stand-off: all of it or none).
std::vector<JointVector> lift_off(const kinematics::SerialChain& chain, const CollisionChecker& checker, const JointVector& q,
                                  const ContactAllowance& allow, const JumpPlanParams& p, double min_lift) {
  const std::vector<JointVector> path =
      straight_along_z_until_blocked(kinematics::IkSolver(chain), q, chain.forward(q), p.standoff, p.approach_steps);
  if (lifted_by(path, p) < min_lift - 1e-12 || !dense_check(checker, path, allow, p.resolution)) return {};
  return path;
}

// The foot's footprint (centre, corners and edge midpoints) at `sole` lies on the mesh's surface.
bool footprint_on(const Mesh& m, const Eigen::Isometry3d& sole, double length, double width) {
  for (const double sx : {-0.5, 0.0, 0.5})
    for (const double sy : {-0.5, 0.0, 0.5})
      if (!on_surface(m, sole * Eigen::Vector3d(sx * length, sy * width, 0), 1e-3)) return false;
  return true;
}

std::vector<Mesh> in_frame(const std::vector<Mesh>& meshes, const Eigen::Isometry3d& T_new_old) {
  std::vector<Mesh> out = meshes;
  for (auto& m : out)
    for (auto& v : m.vertices) v = T_new_old * v;
  return out;
}

// The mobile configuration (foot B on the standing surface) and the predefined move to P_conv: foot B
// lifted straight off, then a straight joint move, both checked densely. Empty, with `why`, when any
// part fails.
std::vector<JointVector> path_to_convenient(const kinematics::RobotModel& robot, const CollisionChecker& checker_a,
                                            const Mesh& standing, const std::string& standing_surface,
                                            const JumpExecutionParams& p, std::string& why) {
  const kinematics::IkSolver ik_a(robot.a_to_b);
  const kinematics::IkResult mobile = ik_a.solve(p.mobile, p.convenient);
  if (mobile.status != kinematics::IkStatus::ok) {
    why = "no IK solution for the mobile configuration: " + mobile.reason;
    return {};
  }
  if (!footprint_on(standing, p.mobile, p.footprint_length, p.footprint_width)) {
    why = fmt::format("foot B's place in the mobile configuration ({:.2f}, {:.2f}) is not on '{}'", p.mobile.translation().x(),
                      p.mobile.translation().y(), standing_surface);
    return {};
  }
  const JumpPlanParams& pp = p.landing.plan;
  std::vector<JointVector> to_conv = lift_off(robot.a_to_b, checker_a, mobile.q, {standing_surface, standing_surface}, pp, pp.standoff);
  if (to_conv.empty() || !dense_check(checker_a, {to_conv.back(), p.convenient}, {standing_surface, ""}, pp.resolution)) {
    why = "the move from the mobile configuration to P_conv is blocked";
    return {};
  }
  to_conv.push_back(p.convenient);
  return to_conv;
}

// The follower's plan for each accepted candidate.
using FollowerPaths = std::map<std::size_t, FollowerPlan>;

// The landing choice's further test: the follower's move from a planned landing (plan_follower).
// Fills `paths` for the candidates it accepts.
LandingAcceptance follower_acceptance(const kinematics::RobotModel& robot, const std::vector<Mesh>& environment,
                                      const std::string& standing_surface, const std::vector<LandingCandidate>& candidates,
                                      const JumpExecutionParams& p, std::uint64_t seed, FollowerPaths& paths) {
  return [&robot, &environment, &standing_surface, &candidates, &p, seed, &paths](std::size_t i, const JumpPlan& plan) -> std::string {
    FollowerPlan fp = plan_follower(robot, environment, candidates[i].pose, standing_surface, candidates[i].surface, plan.waypoints.back(), p,
                                    seed + 7 * i + 1);
    if (!fp) return fp.reason;
    paths[i] = std::move(fp);
    return {};
  };
}

}  // namespace

FollowerPlan plan_follower(const kinematics::RobotModel& robot, const std::vector<Mesh>& environment, const Eigen::Isometry3d& T_footA_footB,
                           const std::string& standing_surface, const std::string& landing_surface, const JointVector& q,
                           const JumpExecutionParams& p, std::uint64_t seed) {
  FollowerPlan out;
  const JumpPlanParams& pp = p.landing.plan;
  const std::vector<Mesh> env_b = in_frame(environment, T_footA_footB.inverse());
  const auto it = std::find_if(env_b.begin(), env_b.end(), [&](const Mesh& m) { return m.name == landing_surface; });
  if (it == env_b.end()) throw core::InputError(fmt::format("follower: no surface named '{}' in the environment", landing_surface));
  if (std::none_of(env_b.begin(), env_b.end(), [&](const Mesh& m) { return m.name == standing_surface; }))
    throw core::InputError(fmt::format("follower: no surface named '{}' in the environment", standing_surface));
  const CollisionChecker checker_b(robot, env_b, BaseFoot::b);
  const std::vector<JointVector> lift = lift_off(robot.b_to_a, checker_b, q, {landing_surface, standing_surface}, pp, p.follower_min_lift_m);
  if (lift.empty()) {
    out.reason = fmt::format("the follower cannot lift off its surface ({:.0f} mm along its normal)", 1e3 * p.follower_min_lift_m);
    return out;
  }
  out.lift_m = lifted_by(lift, pp);
  out.place = p.mobile.inverse();  // T_footB_footA of the mobile configuration
  if (!footprint_on(*it, out.place, p.footprint_length, p.footprint_width)) {
    out.reason = fmt::format("the follower's place ({:.2f}, {:.2f}) in the landing foot's frame is not on '{}'", out.place.translation().x(),
                             out.place.translation().y(), landing_surface);
    return out;
  }
  // Planned with the surface it left moved follower_clearance_m towards the lifted foot (unless
  // it lands on that surface again).
  std::vector<Mesh> env_clear = env_b;
  const Eigen::Vector3d lift_axis = T_footA_footB.inverse().linear().col(2);
  for (auto& m : env_clear)
    if (m.name == standing_surface && standing_surface != landing_surface)
      for (auto& v : m.vertices) v += p.follower_clearance_m * lift_axis;
  const CollisionChecker checker_clear(robot, env_clear, BaseFoot::b);
  const JumpPlan fp = plan_jump(robot, checker_clear, lift.back(), out.place, {landing_surface, landing_surface}, pp, seed);
  if (!fp) {
    out.reason = "the follower cannot follow: " + fp.reason;
    return out;
  }
  out.path = lift;
  out.path.insert(out.path.end(), fp.waypoints.begin() + 1, fp.waypoints.end());
  out.planned = true;
  return out;
}

const char* to_string(JumpExecutionStatus status) {
  switch (status) {
    case JumpExecutionStatus::jumped: return "jumped";
    case JumpExecutionStatus::not_started: return "not_started";
    case JumpExecutionStatus::holding: return "holding";
    case JumpExecutionStatus::fault_hold: return "fault_hold";
  }
  return "?";
}

JumpExecution execute_jump(const kinematics::RobotModel& robot, const std::vector<Mesh>& environment, const std::string& standing_surface,
                           const std::vector<LandingCandidate>& candidates, const JumpExecutionParams& p, const OutcomeModel& outcomes,
                           std::uint64_t seed) {
  p.validate();
  auto mesh_index = [&](const std::string& name) {
    const auto it = std::find_if(environment.begin(), environment.end(), [&](const Mesh& m) { return m.name == name; });
    if (it == environment.end()) throw core::InputError(fmt::format("jump: no surface named '{}' in the environment", name));
    return static_cast<std::size_t>(it - environment.begin());
  };
  mesh_index(standing_surface);
  if (candidates.empty()) throw core::InputError("jump: no candidate landing poses");
  for (const auto& c : candidates) mesh_index(c.surface);
  const JumpPlanParams& pp = p.landing.plan;
  const CollisionChecker checker_a(robot, environment, BaseFoot::a);
  JumpExecution ex;

  const std::vector<JointVector> to_conv =
      path_to_convenient(robot, checker_a, environment[mesh_index(standing_surface)], standing_surface, p, ex.report);
  if (to_conv.empty()) return ex;
  FollowerPaths follower_of;
  const LandingAcceptance follower = follower_acceptance(robot, environment, standing_surface, candidates, p, seed, follower_of);

  const OutcomeModel model = outcomes ? outcomes : OutcomeModel([](JumpPhase, int, JumpEvent nominal) { return nominal; });
  std::map<JumpPhase, int> visits;
  auto reported = [&](JumpPhase phase, JumpEvent nominal) { return model(phase, visits[phase]++, nominal); };
  const JumpSequence sequence(p.max_retries);
  JumpState& s = ex.state;
  auto feed = [&](JumpEvent e, std::string note = {}) {
    const JumpPhase from = s.phase;
    if (!sequence.handle(s, e))
      throw core::InputError(fmt::format("jump: the outcome model reported {} in phase {}, where it does not apply", to_string(e), to_string(from)));
    ex.log.push_back({from, s.phase, e, s.standing, s.landing, s.same_surface, s.retries, std::move(note)});
  };
  auto segment = [&](const char* name, BaseFoot base, const std::vector<JointVector>& w) {
    ex.segments.push_back({name, base, time_parameterise(w, pp.max_velocity, pp.max_acceleration, pp.sample_period)});
  };

  std::vector<std::string> excluded(candidates.size());
  std::vector<JointVector> since_conv;  // what was executed since P_conv (a retreat goes back along it)
  int plans = 0;
  feed(JumpEvent::start);
  while (!JumpSequence::terminal(s)) {
    switch (s.phase) {
      case JumpPhase::securing_standing:
        feed(reported(s.phase, JumpEvent::standing_confirmed));
        break;
      case JumpPhase::to_convenient:
        segment("to_convenient", BaseFoot::a, to_conv);
        feed(reported(s.phase, JumpEvent::motion_done));
        break;
      case JumpPhase::planning: {
        follower_of.clear();
        ex.landing = plan_landing(robot, checker_a, p.convenient, candidates, {standing_surface, ""}, p.landing, seed + 1000 * plans++, follower,
                                  excluded);
        if (ex.landing) {
          ex.landed = ex.landing.chosen;
          ex.follower_target = follower_of.at(ex.landed).place;
          feed(JumpEvent::plan_ok, fmt::format("landing on candidate {}", ex.landed));
        } else {
          const bool ik = ex.landing.status == LandingChoiceStatus::unreachable;
          feed(ik ? JumpEvent::ik_failed : JumpEvent::plan_failed, ex.landing.reason);
        }
        break;
      }
      case JumpPhase::to_target: {
        const auto& w = ex.landing.plan.waypoints;
        const std::vector<JointVector> flight(w.begin(), w.begin() + static_cast<long>(ex.landing.plan.standoff_index) + 1);
        segment("to_target", BaseFoot::a, flight);
        since_conv = flight;
        feed(reported(s.phase, JumpEvent::motion_done));
        break;
      }
      case JumpPhase::approaching: {
        const auto& w = ex.landing.plan.waypoints;
        const std::vector<JointVector> approach(w.begin() + static_cast<long>(ex.landing.plan.standoff_index), w.end());
        segment("approach", BaseFoot::a, approach);
        since_conv.insert(since_conv.end(), approach.begin() + 1, approach.end());
        feed(reported(s.phase, JumpEvent::motion_done));
        break;
      }
      case JumpPhase::confirming_contact: {
        const JumpEvent e = reported(s.phase, JumpEvent::contact_confirmed);
        if (e == JumpEvent::contact_not_confirmed || e == JumpEvent::timeout) excluded[ex.landed] = "contact not confirmed there";
        feed(e);
        break;
      }
      case JumpPhase::securing_landing:  // a landing magnet that does not confirm ends in fault_hold: no re-plan
        feed(reported(s.phase, JumpEvent::landing_confirmed));
        break;
      case JumpPhase::releasing_standing:
        feed(reported(s.phase, JumpEvent::standing_confirmed));
        break;
      case JumpPhase::following:
        segment("follower", BaseFoot::b, follower_of.at(ex.landed).path);
        feed(reported(s.phase, JumpEvent::motion_done));
        break;
      case JumpPhase::securing_follower:
        feed(reported(s.phase, JumpEvent::standing_confirmed));
        break;
      case JumpPhase::to_mobile:
        feed(reported(s.phase, s.standing == Magnet::releasing ? JumpEvent::standing_confirmed : JumpEvent::landing_confirmed));
        break;
      case JumpPhase::retreating: {
        std::vector<JointVector> back(since_conv.rbegin(), since_conv.rend());
        segment("retreat", BaseFoot::a, back);
        since_conv.clear();
        ex.landed = -1;
        feed(reported(s.phase, JumpEvent::motion_done));
        break;
      }
      default:  // mobile and the terminal phases are not reached inside the loop
        throw std::logic_error(fmt::format("jump executor: phase {} inside the loop", to_string(s.phase)));
    }
  }
  ex.status = s.phase == JumpPhase::done      ? JumpExecutionStatus::jumped
              : s.phase == JumpPhase::holding ? JumpExecutionStatus::holding
                                              : JumpExecutionStatus::fault_hold;
  return ex;
}

kinematics::JointVector mobile_configuration(const kinematics::RobotModel& robot, const JumpExecutionParams& params) {
  const kinematics::IkResult r = kinematics::IkSolver(robot.a_to_b).solve(params.mobile, params.convenient);
  if (r.status != kinematics::IkStatus::ok) throw core::InputError("no IK solution for the mobile configuration: " + r.reason);
  return r.q;
}

}  // namespace ara::planning
