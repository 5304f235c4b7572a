#include <numbers>

#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/planning/jump_planner.hpp"
#include "ara/world/builders.hpp"
#include "ara/sim/scene.hpp"
#include "jump_bench.hpp"
#include "robot_fixture.hpp"

using namespace ara;
using kinematics::JointVector;

namespace {
using test::robot;
}  // namespace

TEST(JumpPlanner, FloorToWallLandsExactlyWithAValidTimedPath) {
  // A wall 0.35 m ahead facing the robot; the landing pose 0.42 m up and 0.15 m to the side.
  const world::Member floor = world::plate("floor", Eigen::Isometry3d::Identity(), 0.5, 0.5, 0.012);
  const world::Member wall = world::plate("target", Eigen::Translation3d(0.35, 0, 0.4) * Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()),
                                          0.8, 1.2, 0.012);
  const planning::CollisionChecker checker(robot(), {sim::mesh_of(floor), sim::mesh_of(wall)});
  // The landing pose 0.42 m up and 0.15 m to the side; the foot's yaw within the wall is the first
  // (in 15 deg steps) that the arm reaches, stand-off included.
  const kinematics::IkSolver ik(robot().a_to_b);
  Eigen::Isometry3d target;
  bool reachable = false;
  for (int k = 0; k < 24 && !reachable; ++k) {
    target = Eigen::Translation3d(0.35, 0.15, 0.42) * Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(k * std::numbers::pi / 12, Eigen::Vector3d::UnitZ());
    reachable = ik.solve(target, robot().a_to_b.mid_range()).status == kinematics::IkStatus::ok &&
                ik.solve(target * Eigen::Translation3d(0, 0, 0.02), robot().a_to_b.mid_range()).status == kinematics::IkStatus::ok;
  }
  ASSERT_TRUE(reachable);
  JointVector conv;
  conv << -0.9, 0.0, -0.6, 0.5, 0.0, 0.0;
  planning::JumpPlanParams p;
  const planning::JumpPlan plan = planning::plan_jump(robot(), checker, conv, target, {"floor", "target"}, p, 3);
  ASSERT_TRUE(plan) << plan.reason;
  EXPECT_TRUE(plan.dense_valid);
  EXPECT_GT(plan.goal_candidates, 0);
  // It ends in contact, exactly at the target.
  const kinematics::PoseError e = kinematics::pose_error(robot().a_to_b.forward(plan.waypoints.back()), target);
  EXPECT_LT(e.position, 1e-5);
  EXPECT_LT(e.rotation, 1e-5);
  EXPECT_TRUE(plan.waypoints.front().isApprox(conv));
  // The timed trajectory: within the velocity and acceleration limits, at rest at both ends.
  const auto& tr = plan.trajectory;
  ASSERT_GT(tr.q.size(), 3u);
  for (std::size_t i = 1; i < tr.q.size(); ++i) {
    const double dt = tr.t[i] - tr.t[i - 1];
    ASSERT_GT(dt, 0);
    EXPECT_LE(((tr.q[i] - tr.q[i - 1]) / dt).cwiseAbs().maxCoeff(), p.max_velocity + 1e-6) << i;
  }
  EXPECT_LE(((tr.q[1] - tr.q[0]) / (tr.t[1] - tr.t[0])).cwiseAbs().maxCoeff(), p.max_acceleration * p.sample_period * 1.01);
  const std::size_t n = tr.q.size();
  EXPECT_LE(((tr.q[n - 1] - tr.q[n - 2]) / (tr.t[n - 1] - tr.t[n - 2])).cwiseAbs().maxCoeff(), p.max_acceleration * p.sample_period * 1.01);
  EXPECT_TRUE(tr.q.back().isApprox(plan.waypoints.back(), 1e-9));
}

TEST(JumpPlanner, UnreachableTargetsAreReportedNotThrown) {
  const world::Member floor = world::plate("floor", Eigen::Isometry3d::Identity(), 0.5, 0.5, 0.012);
  const planning::CollisionChecker checker(robot(), {sim::mesh_of(floor)});
  JointVector conv;
  conv << -0.9, 0.0, -0.6, 0.5, 0.0, 0.0;
  const Eigen::Isometry3d far(Eigen::Translation3d(2.0, 0, 0));
  const planning::JumpPlan plan = planning::plan_jump(robot(), checker, conv, far, {"floor", ""}, {}, 1);
  EXPECT_FALSE(plan);
  EXPECT_NE(plan.reason.find("unreachable"), std::string::npos) << plan.reason;
  Eigen::Isometry3d nan = far;
  nan.translation().x() = std::nan("");
  EXPECT_THROW(planning::plan_jump(robot(), checker, conv, nan, {}, {}, 1), core::InputError);
}

TEST(JumpPlanner, OursSolvesEveryQueryWithValidShorterPaths) {
  bench::JumpBenchOptions o;
  o.count = 12;
  o.seed = 4;
  o.urdf = std::string(ARA_SOURCE_DIR) + "/models/ara.urdf";
  const nlohmann::json r = bench::bench_jump(o);
  SCOPED_TRACE("seed 4: " + r.dump());
  EXPECT_EQ(r["queries"].get<int>(), 12);
  EXPECT_DOUBLE_EQ(r["ours"]["success_rate"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(r["ours"]["valid_rate"].get<double>(), 1.0);
  EXPECT_LT(r["ours"]["path_length_rad"].get<double>(), r["plain"]["path_length_rad"].get<double>());
}

// A straight move that a joint limit stops on the way: straight_along_z refuses it whole, the
// partial form returns it up to the last step within the limits, every pose on the line. The
// configuration is near the follower's seat of generated seed 89, J4 0.05 rad short of its upper limit
// (J4 moves about 9 mrad per mm there; the lift off the floor stopped 15-17 mm up).
TEST(JumpPlanner, AStraightMoveStopsWhereAJointLimitStopsIt) {
  const kinematics::SerialChain& chain = robot().b_to_a;
  const kinematics::IkSolver ik(chain);
  JointVector q;
  q << 0.184, 2.405, -0.618, chain.upper()[3] - 0.05, 2.050, -0.582;
  ASSERT_TRUE(chain.within_limits(q));
  const Eigen::Isometry3d from = chain.forward(q);
  int blocked = 0, whole = 0;
  for (const double d : {0.02, -0.02}) {
    const std::vector<JointVector> part = planning::straight_along_z_until_blocked(ik, q, from, d, 10);
    const std::vector<JointVector> all = planning::straight_along_z(ik, q, from, d, 10);
    ASSERT_FALSE(part.empty());
    EXPECT_EQ((part.front() - q).norm(), 0.0);
    for (std::size_t k = 0; k < part.size(); ++k) {
      EXPECT_TRUE(chain.within_limits(part[k], 1e-9));
      const Eigen::Isometry3d want = from * Eigen::Translation3d(0, 0, d * static_cast<double>(k) / 10);
      EXPECT_LT(kinematics::pose_error(chain.forward(part[k]), want).position, 1e-5) << k;
    }
    if (part.size() == 11) {
      ++whole;
      ASSERT_EQ(all.size(), part.size());
      for (std::size_t k = 0; k < part.size(); ++k) EXPECT_EQ((all[k] - part[k]).norm(), 0.0);
    } else {
      ++blocked;
      EXPECT_TRUE(all.empty());
      EXPECT_GT(part.size(), 1u);  // it stops on the way, not at the start
    }
  }
  EXPECT_EQ(blocked, 1);
  EXPECT_EQ(whole, 1);
}
