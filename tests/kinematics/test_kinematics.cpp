#include <algorithm>
#include <chrono>
#include <random>

#include <gtest/gtest.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/kinematics/kdl_ik.hpp"
#include "ara/kinematics/robot_model.hpp"

using namespace ara;
using namespace ara::kinematics;

namespace {
const RobotModel& model() {
  static const RobotModel m = load_robot_model(std::string(ARA_SOURCE_DIR) + "/models/ara.urdf");
  return m;
}

JointVector random_q(const SerialChain& c, std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = std::uniform_real_distribution<double>(c.lower()[i], c.upper()[i])(rng);
  return q;
}

std::string error_of(const std::string& xml) {
  try {
    parse_robot_model(xml, "bad.urdf");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(RobotModel, LoadsTheArmFromTheUrdf) {
  const RobotModel& m = model();
  ASSERT_EQ(m.a_to_b.joints().size(), 6u);
  EXPECT_EQ(m.a_to_b.joints()[0].name, "j1");
  EXPECT_NEAR(m.a_to_b.joints()[0].lower, -1.4584, 1e-12);
  EXPECT_NEAR(m.a_to_b.joints()[3].upper, 0.849646, 1e-12);
  EXPECT_NEAR(m.a_to_b.joints()[5].velocity, 0.5, 1e-12);
  EXPECT_EQ(m.boxes.size(), 8u);  // two feet and six links
  EXPECT_EQ(m.chain_links.front(), "base_link");
  EXPECT_EQ(m.chain_links.back(), "foot_b");
  // All joints zero: the chain is the sum of its offsets with the fixed pitches; check the length
  // from foot A's sole to foot B's sole against the offsets' total (0.826 m) bent by the pitches.
  const Eigen::Isometry3d T = m.a_to_b.forward(JointVector::Zero());
  EXPECT_LT(T.translation().norm(), 0.826);
  EXPECT_GT(T.translation().norm(), 0.5);
}

TEST(RobotModel, BadUrdfNamesTheElement) {
  const std::string good = core::read_text_file(std::string(ARA_SOURCE_DIR) + "/models/ara.urdf");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  std::string msg = error_of(replaced(R"(<limit lower="-2.8" upper="2.8" effort="10" velocity="0.5"/>)", ""));
  EXPECT_NE(msg.find("j2"), std::string::npos) << msg;
  msg = error_of(replaced(R"(<parent link="link2"/>)", R"(<parent link="nowhere"/>)"));
  EXPECT_NE(msg.find("nowhere"), std::string::npos) << msg;
  msg = error_of("<robot name='x'><link name='a'/>");  // truncated XML
  EXPECT_NE(msg.find("invalid URDF"), std::string::npos) << msg;
  msg = error_of(replaced(R"(<parent link="link4"/><child link="link5"/>)", R"(<parent link="link5"/><child link="link4"/>)"));
  EXPECT_NE(msg, "no error");  // a loop / a link with two parents
  msg = error_of(replaced(R"(<joint name="j3" type="revolute">)", R"(<joint name="j3" type="fixed">)"));
  EXPECT_NE(msg.find("5 revolute joints"), std::string::npos) << msg;
  EXPECT_THROW(load_robot_model("/nonexistent.urdf"), core::InputError);
}

TEST(Kinematics, ForwardAgreesWithKdlAndTheJacobianWithFiniteDifferences) {
  const SerialChain& c = model().a_to_b;
  const KdlIk kdl(c);
  std::mt19937_64 rng(3);
  SCOPED_TRACE("seed 3");
  for (int i = 0; i < 200; ++i) {
    const JointVector q = random_q(c, rng);
    const PoseError e = pose_error(c.forward(q), kdl.forward(q));
    ASSERT_LT(e.position, 1e-12);
    ASSERT_LT(e.rotation, 1e-12);
    Jacobian J;
    const Eigen::Isometry3d T = c.forward(q, J);
    for (int k = 0; k < kDof; ++k) {
      JointVector dq = q;
      dq[k] += 1e-7;
      const Eigen::Isometry3d T2 = c.forward(dq);
      const Eigen::Vector3d dp = (T2.translation() - T.translation()) / 1e-7;
      const Eigen::AngleAxisd aa(T2.linear() * T.linear().transpose());
      ASSERT_LT((dp - J.block<3, 1>(0, k)).norm(), 1e-5);
      ASSERT_LT((aa.angle() * aa.axis() / 1e-7 - J.block<3, 1>(3, k)).norm(), 1e-5);
    }
  }
}

TEST(Kinematics, ReversedChainIsTheInverseOfTheForwardChain) {
  const RobotModel& m = model();
  std::mt19937_64 rng(4);
  SCOPED_TRACE("seed 4");
  for (int i = 0; i < 500; ++i) {
    const JointVector q = random_q(m.a_to_b, rng);
    const Eigen::Isometry3d ab = m.a_to_b.forward(q), ba = m.b_to_a.forward(q);
    ASSERT_LT((ab * ba).matrix().isIdentity(1e-12) ? 0 : 1, 1) << q.transpose();
  }
  EXPECT_TRUE(m.b_to_a.lower().isApprox(m.a_to_b.lower()));
  EXPECT_EQ(m.b_to_a.base(), "foot_b");
}

TEST(Kinematics, LinkPosesEndAtTheTip) {
  const RobotModel& m = model();
  std::mt19937_64 rng(5);
  const JointVector q = random_q(m.a_to_b, rng);
  const auto poses = m.link_poses(q);
  ASSERT_EQ(poses.size(), m.chain_links.size());
  EXPECT_TRUE(poses.back().isApprox(m.a_to_b.forward(q), 1e-12));
  EXPECT_TRUE(poses.front().isApprox(Eigen::Isometry3d::Identity()));
}

// FK(IK(FK(q))) = FK(q) to 1e-5, within limits, for both chains, from the mid-range seed.
TEST(Ik, SolvesEveryReachablePoseOnBothChains) {
  for (const SerialChain* c : {&model().a_to_b, &model().b_to_a}) {
    IkParams p;
    p.time_limit_ms = 50;  // generous for a loaded CI machine; the benchmark holds 5 ms
    const IkSolver solver(*c, p);
    std::mt19937_64 rng(11);
    SCOPED_TRACE(testing::Message() << "seed 11, chain from " << c->base());
    for (int i = 0; i < 300; ++i) {
      const JointVector q = random_q(*c, rng);
      const Eigen::Isometry3d target = c->forward(q);
      const IkResult r = solver.solve(target, c->mid_range());
      ASSERT_EQ(r.status, IkStatus::ok) << r.reason << " for q = " << q.transpose();
      ASSERT_TRUE(c->within_limits(r.q));
      const PoseError e = pose_error(c->forward(r.q), target);
      ASSERT_LT(e.position, 1e-5);
      ASSERT_LT(e.rotation, 1e-5);
    }
  }
}

TEST(Ik, NearestSolutionFirstAndAllDistinctSolutions) {
  const SerialChain& c = model().a_to_b;
  const IkSolver solver(c);
  std::mt19937_64 rng(12);
  SCOPED_TRACE("seed 12");
  int found_all = 0, found_quick = 0;
  for (int i = 0; i < 20; ++i) {
    const JointVector q = random_q(c, rng);
    const Eigen::Isometry3d target = c.forward(q);
    // Seeded at the answer itself: that is the nearest solution.
    const IkResult r = solver.solve(target, q);
    ASSERT_EQ(r.status, IkStatus::ok);
    EXPECT_LT((r.q - q).norm(), 1e-4);
    const auto all = solver.solve_all(target, q, 30.0);
    ASSERT_FALSE(all.empty());
    // Stopping after 50 restarts without a new solution: the same restarts, cut short, so a subset
    // (the nearest solution included); rare solutions may be missed, counted below.
    const auto quick = solver.solve_all(target, q, 30.0, 50);
    ASSERT_FALSE(quick.empty());
    EXPECT_LT((quick.front() - q).norm(), 1e-3);
    for (const auto& s : quick)
      EXPECT_TRUE(std::any_of(all.begin(), all.end(), [&](const JointVector& a) { return (a - s).norm() < 1e-9; }));
    found_all += static_cast<int>(all.size());
    found_quick += static_cast<int>(quick.size());
    EXPECT_LT((all.front() - q).norm(), 1e-3);
    for (std::size_t a = 0; a < all.size(); ++a) {
      EXPECT_LT(pose_error(c.forward(all[a]), target).position, 1e-5);
      for (std::size_t b = a + 1; b < all.size(); ++b) EXPECT_GT((all[a] - all[b]).norm(), 1e-3);
      if (a > 0) {
        EXPECT_LE((all[a - 1] - q).norm(), (all[a] - q).norm());
      }
    }
  }
  EXPECT_GT(found_all, 20);  // some poses have several solutions
  EXPECT_GE(found_quick, 0.9 * found_all) << found_quick << " of " << found_all;
}

TEST(Ik, UnreachableAndBadTargets) {
  const SerialChain& c = model().a_to_b;
  IkParams p;
  p.time_limit_ms = 2;
  const IkSolver solver(c, p);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0, 0);  // the arm is 0.83 m long
  const IkResult r = solver.solve(far, c.mid_range());
  EXPECT_EQ(r.status, IkStatus::unreachable);
  EXPECT_GT(r.error.position, 1.0);
  EXPECT_TRUE(c.within_limits(r.q));
  EXPECT_TRUE(r.reached.isApprox(c.forward(r.q)));
  EXPECT_NE(r.reason.find("closest"), std::string::npos);
  Eigen::Isometry3d nan = far;
  nan.translation().x() = std::nan("");
  EXPECT_THROW(solver.solve(nan, c.mid_range()), core::InputError);
  JointVector bad_seed = c.mid_range();
  bad_seed[2] = std::nan("");
  EXPECT_THROW(solver.solve(far, bad_seed), core::InputError);
  IkParams bad;
  bad.tolerance = -1;
  EXPECT_THROW(IkSolver(c, bad), core::ParameterError);
}
