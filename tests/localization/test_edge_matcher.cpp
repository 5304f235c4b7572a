// Localisation against the drawing's edges (localization/edge_matcher.hpp) and the plane's edges in
// a depth frame (perception/plane_edges.hpp), on cases whose answer is known by construction.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "ara/control/mobile.hpp"
#include "ara/core/error.hpp"
#include "ara/localization/edge_matcher.hpp"
#include "ara/perception/plane_edges.hpp"

using namespace ara;
using localization::DrawnEdge;
using localization::EdgeMatchStatus;
using localization::SeenEdge;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// A 1.2 x 0.6 m plate, counter-clockwise, with a 40 mm square hole.
core::Region plate() {
  core::Region r;
  r.outline = {{0, 0}, {1.2, 0}, {1.2, 0.6}, {0, 0.6}};
  r.holes = {{{0.80, 0.10}, {0.84, 0.10}, {0.84, 0.14}, {0.80, 0.14}}};
  return r;
}

Eigen::Vector2d to_body(const Eigen::Vector3d& pose, const Eigen::Vector2d& p) {
  return Eigen::Rotation2Dd(-pose[2]) * (p - pose.head<2>());
}

// Points every 5 mm along the drawn edges for which `keep` holds (plane coordinates), as a robot at
// `pose` sees them (its base frame), each with the steel's outward direction.
template <class Keep>
std::vector<SeenEdge> seen_from(const Eigen::Vector3d& pose, const std::vector<DrawnEdge>& edges, Keep keep) {
  std::vector<SeenEdge> out;
  for (const DrawnEdge& e : edges) {
    const double len = (e.b - e.a).norm();
    for (double s = 0.0025; s < len; s += 0.005) {
      const Eigen::Vector2d q = e.a + (e.b - e.a) * (s / len);
      if (!keep(q)) continue;
      out.push_back({to_body(pose, q), Eigen::Rotation2Dd(-pose[2]) * e.outward});
    }
  }
  return out;
}
}  // namespace

TEST(EdgeMatcher, DrawnEdgesPointOffTheSteel) {
  for (bool clockwise : {false, true}) {
    core::Region r = plate();
    if (clockwise) {
      std::reverse(r.outline.begin(), r.outline.end());
      std::reverse(r.holes[0].begin(), r.holes[0].end());
    }
    const auto edges = localization::drawn_edges(r);
    ASSERT_EQ(edges.size(), 8u);
    for (const DrawnEdge& e : edges) {
      const Eigen::Vector2d mid = 0.5 * (e.a + e.b);
      EXPECT_TRUE(r.contains(mid - 0.005 * e.outward)) << "clockwise " << clockwise;
      EXPECT_FALSE(r.contains(mid + 0.005 * e.outward)) << "clockwise " << clockwise;
      EXPECT_NEAR(e.outward.norm(), 1.0, 1e-12);
    }
  }
  // Mapped: the outline's first edge by a quarter turn and a shift.
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  T.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(std::numbers::pi / 2).toRotationMatrix();
  T.topRightCorner<2, 1>() = Eigen::Vector2d(1, 2);
  const auto moved = localization::drawn_edges(plate(), T);
  EXPECT_NEAR((moved[0].b - Eigen::Vector2d(1, 3.2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((moved[0].outward - Eigen::Vector2d(1, 0)).norm(), 0.0, 1e-12);
  core::Region bad;
  bad.outline = {{0, 0}, {1, 0}};
  EXPECT_THROW(localization::drawn_edges(bad), std::invalid_argument);
}

// Corner in view (two perpendicular edges and the hole): the whole pose is fixed, and the match
// recovers it from an estimate 15 mm and 1 deg off to 0.1 mm and 0.01 deg.
TEST(EdgeMatcher, ACornerInViewFixesThePose) {
  const auto edges = localization::drawn_edges(plate());
  const Eigen::Vector3d truth(0.55, 0.30, 20 * kDeg);
  const auto seen = seen_from(truth, edges, [](const Eigen::Vector2d& q) { return q.x() > 0.7 && q.y() < 0.35; });
  const Eigen::Vector3d estimate = truth + Eigen::Vector3d(0.012, -0.009, 1.0 * kDeg);
  const auto m = localization::match_edges(seen, estimate, edges, {});
  ASSERT_EQ(m.status, EdgeMatchStatus::ok) << m.reason;
  EXPECT_EQ(m.rows.size(), 3u);
  EXPECT_LT((m.pose.head<2>() - truth.head<2>()).norm(), 1e-4);
  EXPECT_LT(std::abs(m.pose[2] - truth[2]), 0.01 * kDeg);
  EXPECT_EQ(m.paired, m.points);
  EXPECT_LT(m.rms_m, 1e-4);
  for (double s : m.sigmas) EXPECT_GE(s, localization::EdgeMatchParams{}.min_sigma_m);
  // Deterministic.
  const auto again = localization::match_edges(seen, estimate, edges, {});
  EXPECT_EQ(again.pose, m.pose);
}

// Two parallel edges (the plate's long sides, seen from its middle): the heading and the offset
// across them are fixed, the position along them is not. The filter, told only that, moves the
// estimate across and turns it, and leaves it where it was along the edges.
TEST(EdgeMatcher, ParallelEdgesFixOnlyWhatTheyCan) {
  const auto edges = localization::drawn_edges(plate());
  const Eigen::Vector3d truth(0.6, 0.3, 3 * kDeg);
  const auto seen = seen_from(truth, edges, [](const Eigen::Vector2d& q) { return q.x() > 0.3 && q.x() < 0.9 && (q.y() < 1e-9 || q.y() > 0.6 - 1e-9); });
  const Eigen::Vector3d estimate = truth + Eigen::Vector3d(0.02, 0.01, -0.8 * kDeg);
  const auto m = localization::match_edges(seen, estimate, edges, {});
  ASSERT_EQ(m.status, EdgeMatchStatus::ok) << m.reason;
  ASSERT_EQ(m.rows.size(), 2u);
  for (const auto& h : m.rows) EXPECT_LT(std::abs(h[0]), 1e-6) << "a row along the edges: " << h.transpose();
  EXPECT_NEAR(m.pose[0], estimate[0], 1e-9);  // along: as the estimate has it
  EXPECT_NEAR(m.pose[1], truth[1], 1e-4);
  EXPECT_NEAR(m.pose[2], truth[2], 0.01 * kDeg);

  control::Odometry odo(control::DriveParams{}, {estimate[0], estimate[1], estimate[2]});
  // Uncertain before the fix: a fresh filter's covariance is zero, so give it some travel's worth.
  odo.move_by(0, 0, 0.03);
  for (int k = 0; k < 50; ++k) odo.update(0, 0, 0.0, 0.02);
  odo.correct_along({m.pose[0], m.pose[1], m.pose[2]}, m.rows, m.sigmas);
  EXPECT_NEAR(odo.pose().x, estimate[0], 1e-9);
  EXPECT_LT(std::abs(odo.pose().y - truth[1]), std::abs(estimate[1] - truth[1]) / 2);
  // Bad rows are skipped, not applied.
  const control::Pose2 before = odo.pose();
  odo.correct_along({1, 1, 1}, {Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Vector3d::Zero()}, {0.01, 0.01});
  odo.correct_along({1, 1, 1}, {Eigen::Vector3d(0, 1, 0)}, {0.0});
  EXPECT_EQ(odo.pose().x, before.x);
  EXPECT_EQ(odo.pose().y, before.y);
}

// Points that are not drawn edges: the inside of the plate (a stain the camera took for an edge), a
// seen edge whose steel ends the other way, points beyond the gate. They pair with nothing, or
// weigh little, and the pose is still found.
TEST(EdgeMatcher, WhatIsNotADrawnEdgePairsWithNothing) {
  const auto edges = localization::drawn_edges(plate());
  const Eigen::Vector3d truth(0.4, 0.25, -10 * kDeg);
  auto seen = seen_from(truth, edges, [](const Eigen::Vector2d& q) { return q.x() < 0.5 && q.y() < 0.45; });
  const std::size_t good = seen.size();
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector2d q(0.2 + 0.005 * k, 0.3);  // inside
    seen.push_back({to_body(truth, q), Eigen::Rotation2Dd(-truth[2]) * Eigen::Vector2d(0, 1)});
    const Eigen::Vector2d r(0.1 + 0.005 * k, 0.015);  // near the bottom edge, but the steel ends upwards
    seen.push_back({to_body(truth, r), Eigen::Rotation2Dd(-truth[2]) * Eigen::Vector2d(0, 1)});
  }
  const Eigen::Vector3d estimate = truth + Eigen::Vector3d(-0.01, 0.008, 0.5 * kDeg);
  const auto m = localization::match_edges(seen, estimate, edges, {});
  ASSERT_EQ(m.status, EdgeMatchStatus::ok) << m.reason;
  EXPECT_EQ(m.paired, static_cast<int>(good));
  EXPECT_LT((m.pose.head<2>() - truth.head<2>()).norm(), 2e-4);
  EXPECT_LT(std::abs(m.pose[2] - truth[2]), 0.02 * kDeg);
}

TEST(EdgeMatcher, SaysWhyItFixesNothing) {
  const auto edges = localization::drawn_edges(plate());
  const Eigen::Vector3d truth(0.6, 0.3, 0.0);
  // Nothing seen, or too little.
  auto m = localization::match_edges({}, truth, edges, {});
  EXPECT_EQ(m.status, EdgeMatchStatus::too_few_points);
  EXPECT_NE(m.reason.find("at least"), std::string::npos) << m.reason;
  EXPECT_TRUE(m.rows.empty());
  // Edges 8 cm from where the estimate puts them: beyond the gate, nothing pairs.
  const auto seen = seen_from(truth, edges, [](const Eigen::Vector2d& q) { return q.x() > 0.7 && q.y() < 0.35; });
  m = localization::match_edges(seen, truth + Eigen::Vector3d(0.08, 0.08, 0), edges, {});
  EXPECT_EQ(m.status, EdgeMatchStatus::too_few_points);
  // A correction beyond the limit: refused, the estimate left as it was.
  localization::EdgeMatchParams tight;
  tight.max_correction_m = 0.005;
  m = localization::match_edges(seen, truth + Eigen::Vector3d(0.012, 0, 0), edges, tight);
  EXPECT_EQ(m.status, EdgeMatchStatus::too_far) << m.reason;
  EXPECT_EQ(m.pose, truth + Eigen::Vector3d(0.012, 0, 0));
  // A few points on one short edge fix nothing to 2 cm once they count as few independent ones.
  localization::EdgeMatchParams few;
  few.independent_points = 1;
  few.point_sigma_m = 0.03;
  m = localization::match_edges(seen, truth, edges, few);
  EXPECT_EQ(m.status, EdgeMatchStatus::unobservable) << m.reason;
  // As many points again 15 mm inside the edges, the steel seen to end the same way (the edge of a
  // stain without returns): within the gate, but the pairs do not agree; refused.
  auto stained = seen;
  for (const SeenEdge& e : seen) stained.push_back({e.p - 0.015 * e.outward, e.outward});
  m = localization::match_edges(stained, truth, edges, {});
  EXPECT_EQ(m.status, EdgeMatchStatus::inconsistent) << m.reason;
  EXPECT_GT(m.rms_m, localization::EdgeMatchParams{}.max_rms_m);
  EXPECT_THROW(localization::match_edges(seen, Eigen::Vector3d(std::nan(""), 0, 0), edges, {}), core::InputError);
  localization::EdgeMatchParams bad;
  bad.min_sigma_m = 0.05;
  EXPECT_THROW(bad.validate(), core::ParameterError);
}

namespace {
// An organised cloud of a camera 0.55 m above a plate, looking 45 deg down: points where the ray meets
// the plate's rectangle (camera frame), NaN where it misses; `hole`: rays through it are NaN too.
struct Scene {
  core::CameraIntrinsics K;
  Eigen::Isometry3d T_plate_camera = Eigen::Isometry3d::Identity();
  double x0 = 0.1, x1 = 0.75, y0 = -0.25, y1 = 0.2;  // the plate's rectangle, plate frame
  Eigen::Vector3d on_plane() const { return T_plate_camera.inverse() * Eigen::Vector3d::Zero(); }
  Eigen::Vector3d normal() const { return T_plate_camera.inverse().linear() * Eigen::Vector3d::UnitZ(); }
  Scene() {
    // Optical frame: z ahead, x right, y down. The camera at (0, 0, 0.55) looks along plate +x, 45 deg down.
    Eigen::Matrix3d R;
    R.col(2) = Eigen::Vector3d(std::cos(45 * kDeg), 0, -std::sin(45 * kDeg));
    R.col(0) = Eigen::Vector3d(0, -1, 0);
    R.col(1) = R.col(2).cross(R.col(0));
    T_plate_camera.linear() = R;
    T_plate_camera.translation() = Eigen::Vector3d(0, 0, 0.55);
  }
  core::Cloud render(const Eigen::Vector2d& box_min = {1, 1}, const Eigen::Vector2d& box_max = {1, 1}) const {
    core::Cloud c;
    c.width = K.width, c.height = K.height;
    c.points.assign(static_cast<std::size_t>(c.width) * c.height, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const Eigen::Vector3d d = T_plate_camera.linear() * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
        const Eigen::Vector3d o = T_plate_camera.translation();
        if (d.z() >= 0) continue;
        const Eigen::Vector3d p = o + d * (-o.z() / d.z());
        // A box standing 5 cm on the plate hides what is behind it: its top face is enough here.
        const Eigen::Vector3d top = o + d * ((0.05 - o.z()) / d.z());
        const bool on_box = top.x() > box_min.x() && top.x() < box_max.x() && top.y() > box_min.y() && top.y() < box_max.y();
        if (on_box) {
          c.points[static_cast<std::size_t>(v) * c.width + u] = (T_plate_camera.inverse() * top).cast<float>();
          continue;
        }
        if (p.x() < x0 || p.x() > x1 || p.y() < y0 || p.y() > y1) continue;
        c.points[static_cast<std::size_t>(v) * c.width + u] = (T_plate_camera.inverse() * p).cast<float>();
      }
    return c;
  }
};
}  // namespace

// The plate's edges as the depth frame shows them: every edge point within 3 mm of a true edge,
// its outward direction off the steel; the image's border and the depth range give none.
TEST(PlaneEdges, FindsTheSteelsEdgesAndNotTheViewsLimits) {
  const Scene s;
  const core::Cloud cloud = s.render();
  const auto edges = perception::plane_edges(cloud, s.K, s.on_plane(), s.normal(), 0.45, 1.0, {});
  ASSERT_GT(edges.size(), 100u);
  int near_side = 0, far_side = 0, left = 0, right = 0;
  for (const auto& e : edges) {
    const Eigen::Vector3d p = s.T_plate_camera * e.p, d = s.T_plate_camera.linear() * e.outward;
    EXPECT_NEAR(p.z(), 0.0, 1e-9);
    const double dist = std::min({std::abs(p.x() - s.x0), std::abs(p.x() - s.x1), std::abs(p.y() - s.y0), std::abs(p.y() - s.y1)});
    EXPECT_LT(dist, 0.003) << p.transpose();
    // Off the steel: the outward direction leaves the rectangle.
    const Eigen::Vector3d beyond = p + 0.01 * d;
    EXPECT_TRUE(beyond.x() < s.x0 || beyond.x() > s.x1 || beyond.y() < s.y0 || beyond.y() > s.y1) << p.transpose() << " / " << d.transpose();
    near_side += std::abs(p.x() - s.x0) < 0.003;
    far_side += std::abs(p.x() - s.x1) < 0.003;
    left += std::abs(p.y() - s.y1) < 0.003;
    right += std::abs(p.y() - s.y0) < 0.003;
  }
  // The near end (x0 = 0.1 m) is below the view; the far end and both sides are in it.
  EXPECT_EQ(near_side, 0);
  EXPECT_GT(far_side, 20);
  EXPECT_GT(left, 20);
  EXPECT_GT(right, 20);
  // A depth range that ends on the plate makes no edge there.
  const auto short_range = perception::plane_edges(cloud, s.K, s.on_plane(), s.normal(), 0.45, 0.7, {});
  for (const auto& e : short_range) EXPECT_LT(e.p.z(), 0.7);
  EXPECT_FALSE(short_range.empty());
  for (const auto& e : short_range) EXPECT_GT(std::abs((s.T_plate_camera * e.p).x() - s.x1), 0.01);
}

TEST(PlaneEdges, DropoutAndWhatStandsOnThePlateAreNoEdges) {
  const Scene s;
  core::Cloud cloud = s.render({0.35, -0.05}, {0.45, 0.05});  // a box on the plate
  // Lone dropouts in every 7th pixel of every 5th row.
  for (int v = 0; v < cloud.height; v += 5)
    for (int u = 0; u < cloud.width; u += 7) cloud.points[static_cast<std::size_t>(v) * cloud.width + u].setConstant(std::nanf(""));
  const auto edges = perception::plane_edges(cloud, s.K, s.on_plane(), s.normal(), 0.45, 1.0, {});
  ASSERT_GT(edges.size(), 50u);
  for (const auto& e : edges) {
    const Eigen::Vector3d p = s.T_plate_camera * e.p;
    const double dist = std::min({std::abs(p.x() - s.x0), std::abs(p.x() - s.x1), std::abs(p.y() - s.y0), std::abs(p.y() - s.y1)});
    // A dropout next to the edge moves its point by up to 1.5 samples (8 mm at the far end).
    EXPECT_LT(dist, 0.01) << "an edge that is not the plate's: " << p.transpose();
  }
  core::Cloud flat;
  flat.width = 10, flat.height = 1, flat.points.resize(10);
  EXPECT_THROW(perception::plane_edges(flat, s.K, s.on_plane(), s.normal(), 0.45, 1.0, {}), core::InputError);
  EXPECT_THROW(perception::plane_edges(cloud, s.K, s.on_plane(), Eigen::Vector3d::Zero(), 0.45, 1.0, {}), core::InputError);
  perception::PlaneEdgeParams bad;
  bad.run = 0;
  EXPECT_THROW(perception::plane_edges(cloud, s.K, s.on_plane(), s.normal(), 0.45, 1.0, bad), core::ParameterError);
}

// A turn in place takes its heading from the gyro and none of its position from the skidding wheels.
TEST(Odometry, ATurnInPlaceIgnoresTheWheelsDistance) {
  control::DriveParams d;
  control::Odometry odo(d, {0.1, 0.2, 0.3});
  long l = 0, r = 0;
  for (int k = 0; k < 100; ++k) {
    l -= 30, r += 40;  // the wheels skid unevenly: counted, 5 ticks a step forward
    odo.turn_in_place(l, r, 0.5, 0.02);
  }
  EXPECT_DOUBLE_EQ(odo.pose().x, 0.1);
  EXPECT_DOUBLE_EQ(odo.pose().y, 0.2);
  EXPECT_NEAR(odo.pose().phi, 0.3 + 0.5 * 100 * 0.02, 1e-9);  // the bias starts at zero
  // The next update counts from where the turn left the counters: no distance.
  odo.update(l, r, 0.0, 0.02);
  EXPECT_DOUBLE_EQ(odo.pose().x, 0.1);
  EXPECT_GT(odo.covariance()(2, 2), 0.0);
}
