// The jump executed end to end against simulated outcomes: nominal, retreat and re-plan, faults.
#include <numbers>

#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/world/builders.hpp"
#include "ara/sim/scene.hpp"
#include "robot_fixture.hpp"

using namespace ara;
using namespace ara::planning;
using kinematics::JointVector;

namespace {
using test::robot;

// Foot A on a floor plate (foot B's mobile place, 0.3 m behind, on it too), a landing plate beyond
// a gap at the same height.
std::vector<Mesh> scene() {
  return {sim::mesh_of(world::plate("floor", Eigen::Isometry3d(Eigen::Translation3d(-0.15, 0, 0)), 0.7, 0.5, 0.012)),
          sim::mesh_of(world::plate("target", Eigen::Isometry3d(Eigen::Translation3d(0.6, 0.1, 0)), 0.7, 0.8, 0.01))};
}

// Two landing poses on the target plate from which the follower can also reach its place (the
// screen and the follower's plan decide that; the tests below check the geometry of the result).
std::vector<LandingCandidate> candidates() {
  auto at = [](double x, double y, int k) {
    return LandingCandidate{Eigen::Translation3d(x, y, 0) * Eigen::AngleAxisd(k * std::numbers::pi / 12, Eigen::Vector3d::UnitZ()), "target"};
  };
  return {at(0.35, 0.1, 15), at(0.4, 0.1, 14)};
}

std::vector<JumpPhase> phases(const JumpExecution& ex) {
  std::vector<JumpPhase> out;
  for (const auto& r : ex.log) out.push_back(r.to);
  return out;
}

// The log replayed through the sequence (the whole state, sensors included) is safe at every step.
void expect_safe_and_continuous(const JumpExecution& ex) {
  const JumpSequence sequence(JumpExecutionParams{}.max_retries);
  JumpState st;
  for (const auto& r : ex.log) {
    ASSERT_TRUE(sequence.handle(st, r.event)) << to_string(r.event) << " in " << to_string(st);
    EXPECT_EQ(st.phase, r.to);
    EXPECT_EQ(st.standing, r.standing);
    EXPECT_EQ(st.landing, r.landing);
    EXPECT_TRUE(JumpSequence::safe(st)) << to_string(r.from) << " -> " << to_string(st);
  }
  for (std::size_t i = 1; i < ex.segments.size(); ++i)
    EXPECT_LT((ex.segments[i].trajectory.q.front() - ex.segments[i - 1].trajectory.q.back()).norm(), 1e-9)
        << ex.segments[i - 1].name << " -> " << ex.segments[i].name;
}
}  // namespace

TEST(JumpExecutor, NominalJumpLandsAndTheFollowerReachesTheMobileConfiguration) {
  const auto cands = candidates();
  const JumpExecution ex = execute_jump(robot(), scene(), "floor", cands, {}, {}, 3);
  ASSERT_TRUE(ex.report.empty()) << ex.report;
  ASSERT_EQ(ex.state.phase, JumpPhase::done) << ex.state.report << " / " << ex.landing.reason;
  EXPECT_EQ(ex.status, JumpExecutionStatus::jumped);
  EXPECT_TRUE(ex);
  EXPECT_EQ(ex.landing.status, LandingChoiceStatus::chosen);
  using P = JumpPhase;
  const std::vector<P> expected = {P::securing_standing, P::to_convenient, P::planning, P::to_target, P::approaching,
                                   P::confirming_contact, P::securing_landing, P::releasing_standing, P::following,
                                   P::securing_follower, P::to_mobile, P::to_mobile, P::done};
  EXPECT_EQ(phases(ex), expected);
  expect_safe_and_continuous(ex);
  EXPECT_EQ(ex.landed, 0);
  ASSERT_EQ(ex.segments.size(), 4u);
  EXPECT_EQ(ex.segments[0].name, "to_convenient");
  EXPECT_EQ(ex.segments[3].name, "follower");
  EXPECT_EQ(ex.segments[3].base, BaseFoot::b);
  // Ground truth: foot B lands exactly on the candidate; foot A ends at its place, in the mobile
  // configuration relative to foot B: both soles in one plane, 0.30 m apart.
  const JointVector q_land = ex.segments[2].trajectory.q.back();
  EXPECT_LT(kinematics::pose_error(robot().a_to_b.forward(q_land), cands[0].pose).position, 1e-5);
  const JointVector q_end = ex.segments[3].trajectory.q.back();
  EXPECT_LT(kinematics::pose_error(robot().b_to_a.forward(q_end), ex.follower_target).position, 1e-5);
  EXPECT_LT(kinematics::pose_error(robot().b_to_a.forward(q_end), ex.follower_target).rotation, 1e-5);
  EXPECT_NEAR(ex.follower_target.translation().z(), 0.0, 1e-12);
  EXPECT_NEAR(ex.follower_target.translation().norm(), 0.30, 1e-9);
  EXPECT_LT((ex.follower_target.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  // Foot A's place in the standing frame: on the target plate (x >= 0.25 + half its length).
  const Eigen::Isometry3d foot_a_new = cands[0].pose * ex.follower_target;
  EXPECT_GT(foot_a_new.translation().x(), 0.25 + 0.14 - 1e-9);
  // The magnets at the end: both untouched, on the new surface.
  EXPECT_EQ(ex.log.back().standing, Magnet::untouched);
  EXPECT_EQ(ex.log.back().landing, Magnet::untouched);
}
TEST(JumpExecutor, UnconfirmedContactRetreatsToConvAndLandsOnTheNextCandidate) {
  const auto cands = candidates();
  const OutcomeModel contact_fails_once = [](JumpPhase phase, int visit, JumpEvent nominal) {
    return phase == JumpPhase::confirming_contact && visit == 0 ? JumpEvent::contact_not_confirmed : nominal;
  };
  const JumpExecution ex = execute_jump(robot(), scene(), "floor", cands, {}, contact_fails_once, 3);
  ASSERT_EQ(ex.state.phase, JumpPhase::done) << ex.state.report;
  expect_safe_and_continuous(ex);
  EXPECT_EQ(ex.state.retries, 1);
  EXPECT_EQ(ex.landed, 1);
  EXPECT_EQ(ex.landing.outcomes[0].reason, "excluded: contact not confirmed there");
  const auto ph = phases(ex);
  ASSERT_NE(std::find(ph.begin(), ph.end(), JumpPhase::retreating), ph.end());
  // The retreat goes back to P_conv, the second landing is exactly on candidate 1.
  std::vector<std::string> names;
  for (const auto& sgm : ex.segments) names.push_back(sgm.name);
  const std::vector<std::string> expected = {"to_convenient", "to_target", "approach", "retreat", "to_target", "approach", "follower"};
  EXPECT_EQ(names, expected);
  EXPECT_LT((ex.segments[3].trajectory.q.back() - JumpExecutionParams{}.convenient).norm(), 1e-12);
  EXPECT_LT(kinematics::pose_error(robot().a_to_b.forward(ex.segments[5].trajectory.q.back()), cands[1].pose).position, 1e-5);
  // While the first contact failed, the standing foot stayed touched.
  for (const auto& r : ex.log) {
    if (r.to == JumpPhase::retreating) {
      EXPECT_EQ(r.standing, Magnet::touched);
    }
  }
}

TEST(JumpExecutor, FaultsHoldBothMagnetsTouchedAndNeverReleaseAFoot) {
  const auto cands = candidates();
  // The landing magnet's sensors disagree while securing it: fault_hold, the standing foot still held.
  const OutcomeModel disagree = [](JumpPhase phase, int, JumpEvent nominal) {
    return phase == JumpPhase::securing_landing ? JumpEvent::landing_disagree : nominal;
  };
  const JumpExecution held = execute_jump(robot(), scene(), "floor", cands, {}, disagree, 3);
  EXPECT_EQ(held.state.phase, JumpPhase::fault_hold);
  EXPECT_EQ(held.status, JumpExecutionStatus::fault_hold);
  EXPECT_FALSE(held);
  EXPECT_EQ(held.state.report, "landing magnet sensors disagree");
  EXPECT_EQ(held.log.back().standing, Magnet::touched);
  EXPECT_EQ(held.log.back().landing, Magnet::touching);
  expect_safe_and_continuous(held);
  // The standing magnet never confirms: fault_hold before anything moves, both commanded touched.
  const OutcomeModel no_standing = [](JumpPhase phase, int, JumpEvent nominal) {
    return phase == JumpPhase::securing_standing ? JumpEvent::timeout : nominal;
  };
  const JumpExecution stopped = execute_jump(robot(), scene(), "floor", cands, {}, no_standing, 3);
  EXPECT_EQ(stopped.state.phase, JumpPhase::fault_hold);
  EXPECT_EQ(stopped.state.report, "standing magnet did not confirm touched");
  EXPECT_EQ(stopped.log.back().landing, Magnet::touching);
  EXPECT_TRUE(stopped.segments.empty());
  // The landing magnet times out: it may be half attached, so it is not pulled off; no re-plan.
  const OutcomeModel landing_magnet_dead = [](JumpPhase phase, int, JumpEvent nominal) {
    return phase == JumpPhase::securing_landing ? JumpEvent::timeout : nominal;
  };
  const JumpExecution spent = execute_jump(robot(), scene(), "floor", cands, {}, landing_magnet_dead, 3);
  EXPECT_EQ(spent.state.phase, JumpPhase::fault_hold);
  EXPECT_EQ(spent.state.report, "landing magnet did not confirm touched");
  EXPECT_EQ(spent.state.retries, 0);
  EXPECT_EQ(spent.segments.size(), 3u);  // to_convenient, to_target, approach
  for (const auto& r : spent.log) EXPECT_NE(r.standing, Magnet::releasing) << to_string(r.to);
  expect_safe_and_continuous(spent);
  // Power lost while the follower moves (the landing foot holds): both commanded touched,
  // nothing confirmed while the sensors are dark.
  const OutcomeModel dark = [](JumpPhase phase, int, JumpEvent nominal) {
    return phase == JumpPhase::following ? JumpEvent::power_lost : nominal;
  };
  const JumpExecution lost = execute_jump(robot(), scene(), "floor", cands, {}, dark, 3);
  EXPECT_EQ(lost.state.phase, JumpPhase::fault_hold);
  EXPECT_EQ(lost.state.report, "power lost");
  EXPECT_FALSE(lost.state.powered);
  EXPECT_EQ(lost.log.back().standing, Magnet::touching);
  EXPECT_EQ(lost.log.back().landing, Magnet::touching);
  expect_safe_and_continuous(lost);
}

TEST(JumpExecutor, NoReachableCandidateRetriesThenHolds) {
  const std::vector<LandingCandidate> far = {{Eigen::Isometry3d(Eigen::Translation3d(0.6, 0.3, 0)), "target"}};
  const JumpExecution ex = execute_jump(robot(), scene(), "floor", far, {}, {}, 3);
  EXPECT_EQ(ex.state.phase, JumpPhase::holding);
  EXPECT_EQ(ex.status, JumpExecutionStatus::holding);
  EXPECT_EQ(ex.state.report, "no plan to the landing pose");
  int ik_failures = 0;
  for (const auto& r : ex.log) ik_failures += r.event == JumpEvent::ik_failed;
  EXPECT_EQ(ik_failures, JumpExecutionParams{}.max_retries + 1);
  EXPECT_EQ(ex.landing.outcomes[0].reason, "unreachable: no IK solution for the landing pose");
}

TEST(JumpExecutor, BadInputThrows) {
  const auto cands = candidates();
  EXPECT_THROW(execute_jump(robot(), scene(), "nowhere", cands, {}, {}, 1), core::InputError);
  EXPECT_THROW(execute_jump(robot(), scene(), "floor", {{cands[0].pose, "nowhere"}}, {}, {}, 1), core::InputError);
  EXPECT_THROW(execute_jump(robot(), scene(), "floor", {}, {}, {}, 1), core::InputError);
  const OutcomeModel nonsense = [](JumpPhase, int, JumpEvent) { return JumpEvent::plan_ok; };
  EXPECT_THROW(execute_jump(robot(), scene(), "floor", cands, {}, nonsense, 1), core::InputError);
  JumpExecutionParams bad;
  bad.max_retries = -1;
  EXPECT_THROW(execute_jump(robot(), scene(), "floor", cands, bad, {}, 1), core::InputError);
  // The follower's lift must clear the plane it keeps clear of, and cannot go past the stand-off.
  for (const double lift : {0.01, 0.005, 0.021}) {
    bad = {};
    bad.follower_min_lift_m = lift;
    EXPECT_THROW(bad.validate(), core::ParameterError) << lift;
  }
  bad.follower_min_lift_m = JumpExecutionParams{}.landing.plan.standoff;
  EXPECT_NO_THROW(bad.validate());
}

TEST(JumpExecutor, BothFeetMustHaveSteelUnderThem) {
  const auto cands = candidates();
  // A landing plate just big enough for foot B: the follower's place, 0.30 m away, is off it.
  const Eigen::Vector3d c = cands[0].pose.translation();
  const std::vector<Mesh> small_target = {scene()[0], sim::mesh_of(world::plate("target", Eigen::Isometry3d(Eigen::Translation3d(c)), 0.32, 0.32, 0.01))};
  const JumpExecution ex = execute_jump(robot(), small_target, "floor", {cands[0]}, {}, {}, 3);
  EXPECT_EQ(ex.state.phase, JumpPhase::holding);
  EXPECT_EQ(ex.landing.outcomes[0].reason, "the follower's place (-0.30, -0.00) in the landing foot's frame is not on 'target'");
  EXPECT_EQ(ex.landing.outcomes[0].status, LandingStatus::not_accepted);
  EXPECT_EQ(ex.landing.status, LandingChoiceStatus::no_landing);
  EXPECT_TRUE(ex.segments.size() == 1 && ex.segments[0].name == "to_convenient");  // it never left P_conv
  // A floor just big enough for foot A: foot B's mobile place is off it, the jump does not start.
  const std::vector<Mesh> small_floor = {sim::mesh_of(world::plate("floor", Eigen::Isometry3d::Identity(), 0.3, 0.3, 0.012)), scene()[1]};
  const JumpExecution none = execute_jump(robot(), small_floor, "floor", cands, {}, {}, 3);
  EXPECT_EQ(none.report, "foot B's place in the mobile configuration (-0.30, 0.00) is not on 'floor'");
  EXPECT_EQ(none.state.phase, JumpPhase::mobile);
  EXPECT_EQ(none.status, JumpExecutionStatus::not_started);
  EXPECT_TRUE(none.log.empty());
}

// The follower planned from the landing as seated, not as planned: foot B's guarded touch-down and
// compliant seat leave it millimetres and a degree or two from the plan, the arm degrees away. The
// path starts exactly at the seated angles, is collision-free at the dense resolution in foot B's
// frame, ends at the mobile configuration's place, and is the same for the same seed.
TEST(JumpExecutor, TheFollowerIsPlannedFromTheLandingAsSeated) {
  const auto cands = candidates();
  const JumpExecution ex = execute_jump(robot(), scene(), "floor", cands, {}, {}, 3);
  ASSERT_EQ(ex.status, JumpExecutionStatus::jumped);
  const JointVector q_plan = ex.segments[2].trajectory.q.back();
  const Eigen::Isometry3d seated = cands[0].pose * Eigen::Translation3d(0.008, 0.002, 0) * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ());
  const kinematics::IkResult ik = kinematics::IkSolver(robot().a_to_b).solve(seated, q_plan);
  ASSERT_EQ(ik.status, kinematics::IkStatus::ok) << ik.reason;
  EXPECT_GT((ik.q - q_plan).cwiseAbs().maxCoeff(), 0.5 * std::numbers::pi / 180);  // the planned follower would start degrees away

  const FollowerPlan fp = plan_follower(robot(), scene(), seated, "floor", "target", ik.q, {}, 5);
  ASSERT_TRUE(fp) << fp.reason;
  EXPECT_TRUE(fp.reason.empty());
  EXPECT_EQ((fp.path.front() - ik.q).norm(), 0.0);
  EXPECT_LT(kinematics::pose_error(robot().b_to_a.forward(fp.path.back()), fp.place).position, 1e-5);
  EXPECT_LT(kinematics::pose_error(robot().b_to_a.forward(fp.path.back()), fp.place).rotation, 1e-5);
  EXPECT_LT(kinematics::pose_error(fp.place, JumpExecutionParams{}.mobile.inverse()).position, 1e-12);
  // Collision-free in foot B's frame: the lift (foot A may touch the floor it leaves), then the rest
  // (foot A may touch only the target it comes down on).
  std::vector<Mesh> env_b = scene();
  for (auto& m : env_b)
    for (auto& v : m.vertices) v = seated.inverse() * v;
  const CollisionChecker checker_b(robot(), env_b, BaseFoot::b);
  EXPECT_DOUBLE_EQ(fp.lift_m, JumpPlanParams{}.standoff);  // no joint limit on the way here: all of it
  const std::size_t lift = static_cast<std::size_t>(JumpPlanParams{}.approach_steps) + 1;
  ASSERT_GT(fp.path.size(), lift);
  EXPECT_TRUE(dense_check(checker_b, {fp.path.begin(), fp.path.begin() + lift}, {"target", "floor"}, 0.005));
  EXPECT_TRUE(dense_check(checker_b, {fp.path.begin() + lift - 1, fp.path.end()}, {"target", "target"}, 0.005));
  // The lift raises foot A along its sole's normal by the stand-off.
  const Eigen::Isometry3d a0 = robot().b_to_a.forward(fp.path.front()), a1 = robot().b_to_a.forward(fp.path[lift - 1]);
  EXPECT_NEAR((a0.inverse() * a1).translation().z(), JumpPlanParams{}.standoff, 1e-4);

  const FollowerPlan again = plan_follower(robot(), scene(), seated, "floor", "target", ik.q, {}, 5);
  ASSERT_EQ(again.path.size(), fp.path.size());
  for (std::size_t i = 0; i < fp.path.size(); ++i) EXPECT_EQ((again.path[i] - fp.path[i]).norm(), 0.0);

  // No room for foot A on a target just big enough for foot B; unknown surfaces throw.
  const Eigen::Vector3d c = cands[0].pose.translation();
  const std::vector<Mesh> small = {scene()[0], sim::mesh_of(world::plate("target", Eigen::Isometry3d(Eigen::Translation3d(c)), 0.32, 0.32, 0.01))};
  const FollowerPlan none = plan_follower(robot(), small, seated, "floor", "target", ik.q, {}, 5);
  EXPECT_FALSE(none);
  EXPECT_NE(none.reason.find("is not on 'target'"), std::string::npos) << none.reason;
  EXPECT_THROW(plan_follower(robot(), scene(), seated, "nowhere", "target", ik.q, {}, 5), core::InputError);
  EXPECT_THROW(plan_follower(robot(), scene(), seated, "floor", "nowhere", ik.q, {}, 5), core::InputError);
}
