// Choosing the landing among candidates: known-answer cases for every rejection reason.
#include <numbers>

#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/planning/landing.hpp"
#include "ara/world/builders.hpp"
#include "ara/sim/scene.hpp"
#include "robot_fixture.hpp"

using namespace ara;
using kinematics::JointVector;

namespace {
using test::robot;

JointVector conv() {
  JointVector q;
  q << -0.9, 0.0, -0.6, 0.5, 0.0, 0.0;
  return q;
}

// A landing pose on a plate ahead (beyond a gap), at the first yaw (15 deg steps) whose
// landing pose and stand-off both have IK solutions: checked with IK alone, not with the screen.
Eigen::Isometry3d reachable_landing(double x, double y) {
  const kinematics::IkSolver ik(robot().a_to_b);
  for (int k = 0; k < 24; ++k) {
    const Eigen::Isometry3d t = Eigen::Translation3d(x, y, 0) * Eigen::AngleAxisd(k * std::numbers::pi / 12, Eigen::Vector3d::UnitZ());
    if (ik.solve(t, conv()).status == kinematics::IkStatus::ok &&
        ik.solve(t * Eigen::Translation3d(0, 0, 0.02), conv()).status == kinematics::IkStatus::ok)
      return t;
  }
  ADD_FAILURE() << "no reachable yaw at " << x << ", " << y;
  return Eigen::Isometry3d::Identity();
}
}  // namespace

TEST(Landing, EveryRejectionHasItsReasonAndTheFirstReachableIsChosen) {
  const Eigen::Isometry3d good = reachable_landing(0.35, 0.1), also_good = reachable_landing(0.3, 0.1);
  const Eigen::Isometry3d blocked_pose = reachable_landing(0.35, -0.12);
  // J2 at 3.0 rad (its limit is 2.8): a pose the arm reaches only beyond that limit.
  JointVector q_j2;
  q_j2 << -0.9, 3.0, -0.6, 0.5, 0.3, 0.2;
  const Eigen::Isometry3d j2_pose = robot().a_to_b.forward(q_j2);
  ASSERT_TRUE(kinematics::IkSolver(robot().a_to_b).solve_all(j2_pose, conv(), 3000).solutions.empty());  // ground truth: none within the limits

  const world::Member floor = world::plate("floor", Eigen::Isometry3d::Identity(), 0.4, 0.4, 0.012);
  const world::Member target = world::plate("target", Eigen::Translation3d(0.45, 0, 0) * Eigen::Isometry3d::Identity(), 0.4, 0.6, 0.01);
  // A block standing on the target plate where the third candidate would put the foot.
  const world::Member block = world::plate("block", blocked_pose * Eigen::Translation3d(0, 0, 0.05), 0.08, 0.08, 0.04);
  const planning::CollisionChecker checker(robot(), {sim::mesh_of(floor), sim::mesh_of(target), sim::mesh_of(block)});
  const std::vector<planning::LandingCandidate> candidates = {
      {Eigen::Isometry3d(Eigen::Translation3d(2.0, 0, 0)), "target"},  // 2 m away: the arm is 0.83 m long
      {j2_pose, "target"},
      {blocked_pose, "target"},
      {good, "target"},
      {also_good, "target"},
  };
  const planning::LandingChoice c = planning::plan_landing(robot(), checker, conv(), candidates, {"floor", ""}, {}, 7);
  ASSERT_TRUE(c) << c.reason;
  EXPECT_EQ(c.status, planning::LandingChoiceStatus::chosen);
  ASSERT_EQ(c.outcomes.size(), candidates.size());
  EXPECT_EQ(c.chosen, 3);
  using S = planning::LandingStatus;
  EXPECT_EQ(c.outcomes[0].status, S::unreachable);
  EXPECT_EQ(c.outcomes[0].reason, "unreachable: no IK solution for the landing pose");
  EXPECT_EQ(c.outcomes[1].status, S::joint_limit);
  EXPECT_EQ(c.outcomes[1].reason.rfind("J2 beyond its limit (3.00 rad", 0), 0u) << c.outcomes[1].reason;
  EXPECT_EQ(c.outcomes[1].reason.find("J1"), std::string::npos) << c.outcomes[1].reason;
  EXPECT_EQ(c.outcomes[2].status, S::blocked);
  EXPECT_EQ(c.outcomes[2].reason, "blocked: end_effector / block at the landing pose");
  EXPECT_EQ(c.outcomes[3].status, S::chosen);
  EXPECT_TRUE(c.outcomes[3].reason.empty());
  EXPECT_EQ(c.outcomes[4].status, S::not_tried);
  // The plan lands exactly on the chosen candidate and is valid.
  ASSERT_TRUE(c.plan);
  EXPECT_TRUE(c.plan.dense_valid);
  EXPECT_LT(kinematics::pose_error(robot().a_to_b.forward(c.plan.waypoints.back()), good).position, 1e-5);
}

TEST(Landing, NoneReachableIsReportedWithEveryReason) {
  const world::Member floor = world::plate("floor", Eigen::Isometry3d::Identity(), 0.4, 0.4, 0.012);
  const planning::CollisionChecker checker(robot(), {sim::mesh_of(floor)});
  const std::vector<planning::LandingCandidate> candidates = {{Eigen::Isometry3d(Eigen::Translation3d(2.0, 0, 0)), "a"},
                                                              {Eigen::Isometry3d(Eigen::Translation3d(0, 0, -1.5)), "b"}};
  const planning::LandingChoice c = planning::plan_landing(robot(), checker, conv(), candidates, {"floor", ""}, {}, 1);
  EXPECT_FALSE(c);
  EXPECT_EQ(c.status, planning::LandingChoiceStatus::unreachable);
  EXPECT_EQ(c.chosen, -1);
  EXPECT_EQ(c.reason.rfind("unreachable", 0), 0u) << c.reason;
  for (const auto& o : c.outcomes) {
    EXPECT_EQ(o.status, planning::LandingStatus::unreachable);
    EXPECT_TRUE(planning::rejected(o.status));
    EXPECT_NE(c.reason.find(o.reason), std::string::npos);
  }
}

TEST(Landing, BadInputThrows) {
  const planning::CollisionChecker checker(robot(), {});
  EXPECT_THROW(planning::plan_landing(robot(), checker, conv(), {}, {}, {}, 1), core::InputError);
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan(0, 3) = std::nan("");
  EXPECT_THROW(planning::plan_landing(robot(), checker, conv(), {{nan, "x"}}, {}, {}, 1), core::InputError);
  planning::LandingParams bad;
  bad.screen_ik_attempts = 0;
  EXPECT_THROW(planning::plan_landing(robot(), checker, conv(), {{Eigen::Isometry3d::Identity(), "x"}}, {}, bad, 1), core::InputError);
}
