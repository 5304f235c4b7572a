#include <algorithm>
#include <atomic>
#include <chrono>
#include <random>
#include <thread>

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

Eigen::Isometry3d tz(double z) { return Eigen::Isometry3d(Eigen::Translation3d(0, 0, z)); }
Eigen::Isometry3d rot(double a, const Eigen::Vector3d& axis) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, axis)); }
Eigen::Isometry3d rx(double a) { return rot(a, Eigen::Vector3d::UnitX()); }
Eigen::Isometry3d ry(double a) { return rot(a, Eigen::Vector3d::UnitY()); }
Eigen::Isometry3d rz(double a) { return rot(a, Eigen::Vector3d::UnitZ()); }

// T_footA_footB from models/ara.urdf's joint origins (xyz, rpy) and axes, typed in: each joint is
// Translation * Rot(origin rpy, here pitches only) * Rot(axis, q); `frames` gets every chain link's
// frame: base_link, link1..link6, end_effector, foot_b.
Eigen::Isometry3d hand_fk(const JointVector& q, std::vector<Eigen::Isometry3d>* frames) {
  const Eigen::Isometry3d joint[6] = {
      tz(0.163) * ry(0.4084) * ry(q[0]),       // j1: xyz (0 0 0.163), rpy (0 0.4084 0), axis y
      tz(0.089) * rz(q[1]),                    // j2: xyz (0 0 0.089), axis z
      tz(0.085) * ry(-0.314593) * ry(q[2]),    // j3: xyz (0 0 0.085), rpy (0 -0.314593 0), axis y
      tz(0.15212) * ry(-0.879646) * ry(q[3]),  // j4: xyz (0 0 0.15212), rpy (0 -0.879646 0), axis y
      tz(0.085) * rz(q[4]),                    // j5: xyz (0 0 0.085), axis z
      tz(0.089) * ry(q[5]),                    // j6: xyz (0 0 0.089), axis y
  };
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  frames->assign(1, T);
  for (const auto& j : joint) frames->push_back(T = T * j);
  frames->push_back(T = T * tz(0.163));  // j_end: xyz (0 0 0.163) to end_effector
  frames->push_back(T = T * rx(M_PI));   // j_foot_b: rpy (pi 0 0), z out of foot B's sole
  return T;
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
  for (const auto& j : m.a_to_b.joints()) EXPECT_NEAR(j.effort, 30.0, 1e-12) << j.name;  // the simulation's servo limit
  EXPECT_EQ(m.boxes.size(), 8u);  // two feet and six links
  EXPECT_EQ(m.chain_links.front(), "base_link");
  EXPECT_EQ(m.chain_links.back(), "foot_b");
  const std::vector<std::string> links = {"base_link", "link1", "link2", "link3", "link4", "link5", "link6", "end_effector", "foot_b"};
  EXPECT_EQ(m.chain_links, links);
}

// Known answers: T_footA_footB written out from models/ara.urdf's numbers (typed here, not parsed) as
// the product of elementary transforms, with Eigen only; no project code.
TEST(Kinematics, ForwardMatchesTheUrdfWrittenOutByHand) {
  const RobotModel& m = model();
  const KdlIk kdl(m.a_to_b);
  const JointVector lo = (JointVector() << -1.4584, -2.8, -1.1858407346, -0.620354, -2.8, -1.05).finished();
  const JointVector hi = (JointVector() << 0.6416, 2.8, 0.2641592654, 0.849646, 2.8, 1.05).finished();
  std::vector<JointVector> qs = {JointVector::Zero(), lo, hi,
                                 (JointVector() << lo[0], hi[1], lo[2], hi[3], lo[4], hi[5]).finished(),
                                 (JointVector() << hi[0], lo[1], hi[2], lo[3], hi[4], lo[5]).finished(),
                                 (JointVector() << 0.1, 0.2, -0.3, 0.4, 0.5, -0.6).finished(),
                                 (JointVector() << -0.7, 1.3, -0.9, 0.2, -2.1, 0.8).finished(),
                                 (JointVector() << 0.5, -2.5, 0.1, -0.5, 1.7, -0.3).finished()};
  for (int k = 0; k < kDof; ++k) {  // one joint at a time, the others at zero
    JointVector q = JointVector::Zero();
    q[k] = 0.5 * hi[k] + 0.3 * lo[k];
    qs.push_back(q);
  }
  for (const JointVector& q : qs) {
    SCOPED_TRACE(testing::Message() << "q = " << q.transpose());
    std::vector<Eigen::Isometry3d> frames;
    const Eigen::Isometry3d want = hand_fk(q, &frames);
    const Eigen::Isometry3d got = m.a_to_b.forward(q);
    EXPECT_LT((got.matrix() - want.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    Jacobian J;
    EXPECT_LT((m.a_to_b.forward(q, J).matrix() - want.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((kdl.forward(q).matrix() - want.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    // The reversed chain (foot B standing) is T_footB_footA = the hand product's inverse.
    EXPECT_LT((m.b_to_a.forward(q).matrix() - want.inverse().matrix()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((m.b_to_a.forward(q, J).matrix() - want.inverse().matrix()).cwiseAbs().maxCoeff(), 1e-9);
    // Every link's frame (the collision boxes hang on them) is the hand product up to that link.
    const auto poses = m.link_poses(q);
    ASSERT_EQ(poses.size(), frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i)
      EXPECT_LT((poses[i].matrix() - frames[i].matrix()).cwiseAbs().maxCoeff(), 1e-9) << m.chain_links[i];
  }
}

TEST(Kinematics, ForwardAtPosesWorkedOutOnPaper) {
  const RobotModel& m = model();
  // q = 0: the pitches add up to 0.4084 after j1's offset of 0.163, then 0.4084 - 0.314593 = 0.093807
  // after j3's, then 0.093807 - 0.879646 = -0.785839 after j4's. Rotating by theta about y carries z
  // to (sin theta, 0, cos theta), so foot B sits at the offsets 0.163 (unpitched), 0.089 + 0.085 =
  // 0.174 (at 0.4084), 0.15212 (at 0.093807) and 0.085 + 0.089 + 0.163 = 0.337 (at -0.785839):
  //   x = 0.174 sin 0.4084 + 0.15212 sin 0.093807 + 0.337 sin(-0.785839)
  //     = 0.0691026 + 0.0142490 - 0.2384000 = -0.1550484
  //   z = 0.163 + 0.174 cos 0.4084 + 0.15212 cos 0.093807 + 0.337 cos 0.785839
  //     = 0.163 + 0.1596898 + 0.1514512 + 0.2381899 = 0.7123309
  // and foot B's frame is Ry(-0.785839) Rx(pi): x = (cos, 0, -sin(-0.785839)) = (0.7067950, 0, 0.7074184),
  // y = (0, -1, 0), z = -(sin(-0.785839), 0, cos) = (0.7074184, 0, -0.7067950).
  const Eigen::Isometry3d T0 = m.a_to_b.forward(JointVector::Zero());
  EXPECT_NEAR(T0.translation().x(), -0.1550484, 1e-7);
  EXPECT_NEAR(T0.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(T0.translation().z(), 0.7123309, 1e-7);
  Eigen::Matrix3d R0;
  R0 << 0.7067950, 0, 0.7074184, 0, -1, 0, 0.7074184, 0, -0.7067950;
  EXPECT_LT((T0.linear() - R0).cwiseAbs().maxCoeff(), 1e-7);
  // Foot B standing (the reversed chain): the inverse, rotation R0^T (= R0, symmetric) and position
  // -R0^T t = (0.7067950 * 0.1550484 - 0.7074184 * 0.7123309, 0, 0.7074184 * 0.1550484 + 0.7067950 * 0.7123309)
  //         = (0.1095874 - 0.5039160, 0, 0.1096841 + 0.5034719) = (-0.3943286, 0, 0.6131560).
  const Eigen::Isometry3d B0 = m.b_to_a.forward(JointVector::Zero());
  EXPECT_NEAR(B0.translation().x(), -0.3943286, 2e-7);
  EXPECT_NEAR(B0.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(B0.translation().z(), 0.6131560, 2e-7);
  EXPECT_LT((B0.linear() - R0.transpose()).cwiseAbs().maxCoeff(), 1e-7);
  // q1 = -0.4084, q3 = 0.314593, q4 = 0.879646 cancel the fixed pitches (beyond j3's and j4's
  // limits, which FK does not care about): the arm stands straight up, foot B's sole at the offsets'
  // sum 0.163 + 0.089 + 0.085 + 0.15212 + 0.085 + 0.089 + 0.163 = 0.82612 m, facing down (Rx(pi)).
  const JointVector straight = (JointVector() << -0.4084, 0, 0.314593, 0.879646, 0, 0).finished();
  const Eigen::Isometry3d Ts = m.a_to_b.forward(straight);
  EXPECT_LT((Ts.translation() - Eigen::Vector3d(0, 0, 0.82612)).norm(), 1e-12);
  EXPECT_LT((Ts.linear() - Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()).cwiseAbs().maxCoeff(), 1e-12);
  // Straight up, j2 and j5 turn foot B about the arm's axis: j2 = j5 = pi/4 add up to a quarter turn
  // about z, Rz(pi/2) Rx(pi): x -> (0, 1, 0), y -> (1, 0, 0), z -> (0, 0, -1); the position does not move.
  JointVector turned = straight;
  turned[1] = turned[4] = M_PI / 4;
  const Eigen::Isometry3d Tt = m.a_to_b.forward(turned);
  EXPECT_LT((Tt.translation() - Eigen::Vector3d(0, 0, 0.82612)).norm(), 1e-12);
  Eigen::Matrix3d Rt;
  Rt << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  EXPECT_LT((Tt.linear() - Rt).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RobotModel, BadUrdfNamesTheElement) {
  const std::string good = core::read_text_file(std::string(ARA_SOURCE_DIR) + "/models/ara.urdf");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  std::string msg = error_of(replaced(R"(<limit lower="-2.8" upper="2.8" effort="30" velocity="0.5"/>)", ""));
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
    const IkSolver solver(*c);  // the default bound: 500 attempts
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
    const auto all = solver.solve_all(target, q, 3000).solutions;
    ASSERT_FALSE(all.empty());
    // Stopping after 50 restarts without a new solution: the same restarts, cut short, so a subset
    // (the nearest solution included); rare solutions may be missed, counted below.
    const auto quick = solver.solve_all(target, q, 3000, 50).solutions;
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
  p.max_attempts = 40;
  const IkSolver solver(c, p);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0, 0);  // the arm is 0.83 m long
  const IkResult r = solver.solve(far, c.mid_range());
  EXPECT_EQ(r.status, IkStatus::unreachable);
  EXPECT_EQ(r.attempts, 40);  // every attempt, however long they took
  EXPECT_EQ(solver.solve_all(far, c.mid_range(), 40).status, IkStatus::unreachable);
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

// The safety net is its own status, never a different answer: an unreachable target with a
// timeout far shorter than its attempts take stops with `timeout`, not `unreachable`.
TEST(Ik, TheWallClockSafetyNetReportsTimeout) {
  const SerialChain& c = model().a_to_b;
  IkParams p;
  p.max_attempts = 1000000;
  p.timeout_ms = 1e-3;
  const IkSolver solver(c, p);
  const Eigen::Isometry3d far(Eigen::Translation3d(2.0, 0, 0));
  const IkResult r = solver.solve(far, c.mid_range());
  EXPECT_EQ(r.status, IkStatus::timeout);
  EXPECT_LT(r.attempts, p.max_attempts);
  EXPECT_EQ(r.reason.rfind("timeout", 0), 0u) << r.reason;
  EXPECT_EQ(solver.solve_all(far, c.mid_range(), 1000000).status, IkStatus::timeout);
}

// Same target and seed, same answer to the last bit, however long each attempt took: the search is
// bounded by attempts, so a solve run while another thread keeps this process busy matches.
TEST(Ik, SameInputSameAnswerBitForBit) {
  const SerialChain& c = model().a_to_b;
  const IkSolver solver(c);
  std::mt19937_64 rng(13);
  SCOPED_TRACE("seed 13");
  std::vector<JointVector> targets_q;
  for (int i = 0; i < 50; ++i) targets_q.push_back(random_q(c, rng));
  auto run_all = [&] {
    std::vector<JointVector> out;
    for (const JointVector& q : targets_q) {
      out.push_back(solver.solve(c.forward(q), c.mid_range()).q);
      for (const JointVector& s : solver.solve_all(c.forward(q), c.mid_range(), 300, 50).solutions) out.push_back(s);
    }
    return out;
  };
  const std::vector<JointVector> first = run_all();
  std::atomic<bool> stop = false;
  std::thread busy([&] {
    volatile double x = 0;
    while (!stop) x = x + 1;
  });
  const std::vector<JointVector> loaded = run_all();
  stop = true;
  busy.join();
  ASSERT_EQ(first.size(), loaded.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(first[i], loaded[i]) << i;
}
