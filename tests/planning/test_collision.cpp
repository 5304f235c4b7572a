// FCL-based collision checks against an exact, independent separating-axis test of the boxes.
#include <random>

#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/planning/collision.hpp"
#include "ara/world/builders.hpp"
#include "ara/sim/scene.hpp"
#include "robot_fixture.hpp"

using namespace ara;

namespace {
using test::robot;

struct Obb {
  Eigen::Isometry3d T;
  Eigen::Vector3d half;
};

// The separating-axis theorem for two oriented boxes: 15 candidate axes; overlapping iff none separates.
bool overlap(const Obb& a, const Obb& b) {
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) axes.push_back(a.T.linear().col(i)), axes.push_back(b.T.linear().col(i));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d c = a.T.linear().col(i).cross(b.T.linear().col(j));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  const Eigen::Vector3d d = b.T.translation() - a.T.translation();
  for (const auto& n : axes) {
    double ra = 0, rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += a.half[i] * std::abs(n.dot(a.T.linear().col(i)));
      rb += b.half[i] * std::abs(n.dot(b.T.linear().col(i)));
    }
    if (std::abs(n.dot(d)) > ra + rb + 1e-9) return false;
  }
  return true;
}

std::vector<Obb> robot_boxes(const kinematics::JointVector& q, std::vector<int>& link_index) {
  const auto poses = robot().link_poses(q);
  std::vector<Obb> out;
  link_index.clear();
  for (const auto& b : robot().boxes) {
    const int i = static_cast<int>(std::find(robot().chain_links.begin(), robot().chain_links.end(), b.link) - robot().chain_links.begin());
    out.push_back({poses[i] * b.origin, b.size / 2});
    link_index.push_back(i);
  }
  return out;
}

}  // namespace

TEST(Collision, SelfCollisionAgreesWithAnExactBoxTest) {
  const planning::CollisionChecker checker(robot(), {});
  std::mt19937_64 rng(21);
  SCOPED_TRACE("seed 21");
  const auto lo = robot().a_to_b.lower(), hi = robot().a_to_b.upper();
  int colliding = 0;
  for (int n = 0; n < 2000; ++n) {
    kinematics::JointVector q;
    for (int k = 0; k < 6; ++k) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    std::vector<int> idx;
    const auto boxes = robot_boxes(q, idx);
    bool truth = false;
    for (std::size_t a = 0; a < boxes.size(); ++a)
      for (std::size_t b = a + 1; b < boxes.size(); ++b)
        if (std::abs(idx[a] - idx[b]) > 1 && overlap(boxes[a], boxes[b])) truth = true;
    const auto r = checker.check(q);
    ASSERT_EQ(r.collision, truth) << "q = " << q.transpose() << " fcl says " << r.first;
    colliding += truth;
  }
  // Both outcomes occur, so the comparison means something.
  EXPECT_GT(colliding, 20);
  EXPECT_LT(colliding, 1980);
}

TEST(Collision, EnvironmentAgreesWithAnExactBoxTestAndHonoursAllowedContacts) {
  // A plate (a box, so the exact test applies) hovering in the arm's workspace.
  const world::Member plate = world::plate("plate", Eigen::Translation3d(0.25, 0.05, 0.45) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()),
                                           0.3, 0.25, 0.02);
  const planning::CollisionChecker checker(robot(), {sim::mesh_of(plate)});
  const Obb plate_box{plate.pose * Eigen::Translation3d(0, 0, -0.01), Eigen::Vector3d(0.15, 0.125, 0.01)};
  std::mt19937_64 rng(22);
  SCOPED_TRACE("seed 22");
  const auto lo = robot().a_to_b.lower(), hi = robot().a_to_b.upper();
  int hits = 0;
  for (int n = 0; n < 2000; ++n) {
    kinematics::JointVector q;
    for (int k = 0; k < 6; ++k) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    std::vector<int> idx;
    const auto boxes = robot_boxes(q, idx);
    bool self = false, env = false;
    for (std::size_t a = 0; a < boxes.size(); ++a) {
      env = env || overlap(boxes[a], plate_box);
      for (std::size_t b = a + 1; b < boxes.size(); ++b) self = self || (std::abs(idx[a] - idx[b]) > 1 && overlap(boxes[a], boxes[b]));
    }
    if (self) continue;  // compared above
    ASSERT_EQ(checker.check(q).collision, env) << "q = " << q.transpose();
    hits += env;
  }
  EXPECT_GT(hits, 20);

  // The standing foot resting on its surface: a contact only when it is not the allowed one.
  const world::Member floor = world::plate("floor", Eigen::Isometry3d::Identity(), 1.0, 1.0, 0.012);
  const world::Member sunk = world::plate("floor", Eigen::Translation3d(0, 0, 0.002) * Eigen::Isometry3d::Identity(), 1.0, 1.0, 0.012);
  const planning::CollisionChecker on_floor(robot(), {sim::mesh_of(sunk)});
  kinematics::JointVector q = robot().a_to_b.mid_range();
  const auto r = on_floor.check(q);
  ASSERT_TRUE(r.collision);
  EXPECT_NE(r.first.find("base_link"), std::string::npos) << r.first;
  planning::ContactAllowance allow;
  allow.standing_surface = "floor";
  EXPECT_FALSE(on_floor.check(q, allow).collision) << on_floor.check(q, allow).first;
  (void)floor;
}

TEST(Collision, NearContactAgreesWithTheExactTestOnBothSidesOfTheEarlyOuts) {
  // A small plate parallel to the landing foot's sole, 0.2 mm away from it or 0.2 mm into it: the
  // bounding-box early-out and FCL must both give the exact answer at that scale.
  std::mt19937_64 rng(23);
  SCOPED_TRACE("seed 23");
  const auto lo = robot().a_to_b.lower(), hi = robot().a_to_b.upper();
  int apart = 0, touching = 0;
  for (int n = 0; n < 300; ++n) {
    kinematics::JointVector q;
    for (int k = 0; k < 6; ++k) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    std::vector<int> idx;
    const auto boxes = robot_boxes(q, idx);
    const Eigen::Isometry3d sole = robot().a_to_b.forward(q);  // foot B's sole, z into the foot
    for (const double gap : {2e-4, -2e-4}) {
      // The plate's top face `gap` beyond the sole, facing it.
      const world::Member plate = world::plate("plate", sole * Eigen::Translation3d(0, 0, -gap), 0.1, 0.08, 0.01);
      const Obb plate_box{plate.pose * Eigen::Translation3d(0, 0, -0.005), Eigen::Vector3d(0.05, 0.04, 0.005)};
      bool self = false, env = false;
      for (std::size_t a = 0; a < boxes.size(); ++a) {
        env = env || overlap(boxes[a], plate_box);
        for (std::size_t b = a + 1; b < boxes.size(); ++b) self = self || (std::abs(idx[a] - idx[b]) > 1 && overlap(boxes[a], boxes[b]));
      }
      if (self) break;
      const planning::CollisionChecker checker(robot(), {sim::mesh_of(plate)});
      ASSERT_EQ(checker.check(q).collision, env) << "gap " << gap << " q = " << q.transpose();
      (gap > 0 ? apart : touching) += env ? 0 : 1;
    }
  }
  // Clear at +0.2 mm unless another link reaches the plate, always in contact at -0.2 mm.
  EXPECT_GT(apart, 100);
  EXPECT_EQ(touching, 0);
  // Axis-aligned (foot A's box on a floor): here the bounding boxes alone decide the clear case.
  const kinematics::JointVector q = robot().a_to_b.mid_range();
  for (const double gap : {2e-4, -2e-4}) {
    const world::Member floor = world::plate("floor", Eigen::Isometry3d(Eigen::Translation3d(0, 0, -gap)), 1.0, 1.0, 0.012);
    const planning::CollisionChecker checker(robot(), {sim::mesh_of(floor)});
    EXPECT_EQ(checker.check(q).collision, gap < 0) << "gap " << gap << ": " << checker.check(q).first;
  }
}

TEST(Collision, FootBAsTheBaseIsTheSameRobotSeenFromTheOtherFoot) {
  // Foot B standing (the follower's move): the checker in foot B's frame must agree with the
  // exact test on the boxes posed in that frame, and with the foot-A checker of the same scene.
  const world::Member plate = world::plate("plate", Eigen::Translation3d(0.25, 0.05, 0.45) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()),
                                           0.3, 0.25, 0.02);
  const planning::CollisionChecker checker_b(robot(), {sim::mesh_of(plate)}, planning::BaseFoot::b);
  const Obb plate_box{plate.pose * Eigen::Translation3d(0, 0, -0.01), Eigen::Vector3d(0.15, 0.125, 0.01)};
  std::mt19937_64 rng(24);
  SCOPED_TRACE("seed 24");
  const auto lo = robot().a_to_b.lower(), hi = robot().a_to_b.upper();
  int hits = 0;
  for (int n = 0; n < 1000; ++n) {
    kinematics::JointVector q;
    for (int k = 0; k < 6; ++k) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    std::vector<int> idx;
    auto boxes = robot_boxes(q, idx);
    const Eigen::Isometry3d T_b_a = robot().b_to_a.forward(q);  // the reversed chain
    ASSERT_TRUE(T_b_a.isApprox(robot().a_to_b.forward(q).inverse(), 1e-9));
    bool self = false, env = false;
    for (auto& b : boxes) b.T = T_b_a * b.T;
    for (std::size_t a = 0; a < boxes.size(); ++a) {
      env = env || overlap(boxes[a], plate_box);
      for (std::size_t b = a + 1; b < boxes.size(); ++b) self = self || (std::abs(idx[a] - idx[b]) > 1 && overlap(boxes[a], boxes[b]));
    }
    ASSERT_EQ(checker_b.check(q).collision, self || env) << "q = " << q.transpose();
    hits += env && !self;
    if (n < 100) {
      // The same plate expressed in foot A's frame, checked with foot A as the base.
      world::Member in_a = plate;
      in_a.pose = T_b_a.inverse() * plate.pose;
      const planning::CollisionChecker checker_a(robot(), {sim::mesh_of(in_a)});
      EXPECT_EQ(checker_a.check(q).collision, self || env) << "q = " << q.transpose();
    }
  }
  EXPECT_GT(hits, 10);

  // Foot B standing on its floor: allowed for foot B (the standing foot now), not for foot A.
  const world::Member sunk = world::plate("floor", Eigen::Translation3d(0, 0, 0.002) * Eigen::Isometry3d::Identity(), 1.0, 1.0, 0.012);
  const planning::CollisionChecker on_floor(robot(), {sim::mesh_of(sunk)}, planning::BaseFoot::b);
  const kinematics::JointVector q = robot().a_to_b.mid_range();
  const auto r = on_floor.check(q);
  ASSERT_TRUE(r.collision);
  EXPECT_NE(r.first.find("end_effector"), std::string::npos) << r.first;
  EXPECT_FALSE(on_floor.check(q, {"floor", ""}).collision) << on_floor.check(q, {"floor", ""}).first;
  EXPECT_TRUE(on_floor.check(q, {"", "floor"}).collision);
}

TEST(Collision, BadMeshesAreRejected) {
  planning::Mesh empty{"nothing", {}, {}};
  EXPECT_THROW(planning::CollisionChecker(robot(), {empty}), core::InputError);
  planning::Mesh bad{"bad", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 7}}};
  EXPECT_THROW(planning::CollisionChecker(robot(), {bad}), core::InputError);
  planning::Mesh nan{"nan", {{0, 0, std::nan("")}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  EXPECT_THROW(planning::CollisionChecker(robot(), {nan}), core::InputError);
}
