// The view planner (mission/views.hpp) on a level rectangle whose answer is known by construction:
// the robot's camera (robot.yaml's mount) and its two motions, the turn about the feet's midpoint and
// the straight drive, modelled here as the executive models them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/mission/views.hpp"

using namespace ara;
using control::Pose2;

namespace {

constexpr double kHalf = 0.15;                  // foot A ahead of the feet's midpoint (mobile: foot B 0.3 m behind)
constexpr double kBodyL = 0.19, kBodyW = 0.21;  // robot.yaml's foot_body

// A level face [0, L] x [-W/2, W/2] in the world's x-y plane; foot A's Pose2 is the world's.
struct Rect {
  double L, W;
  bool inside(const Eigen::Vector2d& p, double margin) const {
    return p.x() >= margin && p.x() <= L - margin && std::abs(p.y()) <= 0.5 * W - margin;
  }
};

Pose2 turned(const Pose2& q, double a) {
  const double cx = q.x - kHalf * std::cos(q.phi), cy = q.y - kHalf * std::sin(q.phi);
  return {cx + kHalf * std::cos(q.phi + a), cy + kHalf * std::sin(q.phi + a), q.phi + a};
}

// Both feet's bodies on the face, 1 cm from its edges.
bool feet_fit(const Rect& r, const Pose2& q) {
  for (double along : {0.0, -2 * kHalf})
    for (double a : {-1.0, 1.0})
      for (double b : {-1.0, 1.0}) {
        const double x = along + a * 0.5 * kBodyL, y = b * 0.5 * kBodyW;
        const Eigen::Vector2d c(q.x + x * std::cos(q.phi) - y * std::sin(q.phi), q.y + x * std::sin(q.phi) + y * std::cos(q.phi));
        if (!r.inside(c, 0.01)) return false;
      }
  return true;
}

mission::ViewModel model_on(const Rect& r) {
  mission::ViewModel m;
  m.T_base_camera = core::look_at({0.10, 0.0, 0.55}, {0.8071068, 0.0, -0.1571068}, Eigen::Vector3d::UnitZ());
  m.world = [](const Pose2& q) {
    return Eigen::Isometry3d(Eigen::Translation3d(q.x, q.y, 0.0) * Eigen::AngleAxisd(q.phi, Eigen::Vector3d::UnitZ()));
  };
  m.turned = turned;
  m.turn_fits = [r](const Pose2& q, double a) {
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(a) / (5 * std::numbers::pi / 180))));
    for (int k = 0; k <= steps; ++k)
      if (!feet_fit(r, turned(q, a * k / steps))) return false;
    return true;
  };
  m.room_ahead = [r](const Pose2& q) {
    double s = 0.0;
    for (double t = 0.005; t < 5.0; t += 0.005) {
      if (!feet_fit(r, {q.x + t * std::cos(q.phi), q.y + t * std::sin(q.phi), q.phi})) break;
      s = t;
    }
    return s;
  };
  return m;
}

std::vector<Eigen::Vector3d> samples_of(const Rect& r, double step) {
  std::vector<Eigen::Vector3d> s;
  for (double x = 0.5 * step; x < r.L; x += step)
    for (double y = -0.5 * r.W + 0.5 * step; y < 0.5 * r.W; y += step) s.emplace_back(x, y, 0.0);
  return s;
}

// What the camera sees of `samples` from the frames of one move (the prediction taken as the truth).
void look(const mission::ViewModel& m, const mission::ViewParams& p, const std::vector<Pose2>& frames, std::vector<Eigen::Vector3d>& unseen) {
  std::erase_if(unseen, [&](const Eigen::Vector3d& s) {
    for (const Pose2& f : frames)
      if (mission::sees(m, p, f, s)) return true;
    return false;
  });
}

}  // namespace

// The camera 0.55 m up, 0.10 m ahead of foot A, pitched 45 deg down: its axis meets the plane 0.65 m
// ahead (0.78 m from the camera). Nothing under or behind the camera, nothing farther than 0.8 m from
// it (a disc of 0.58 m about the camera's foot on the plane), nothing outside the image (less its 5 %
// margin: a point 0.45 m ahead is 0.64 m along the axis, and 0.42 m to the side is 0.66 of that
// against tan(29.3 deg) = 0.56).
TEST(Views, WhatTheCameraSees) {
  const mission::ViewModel m = model_on({2, 2});
  const mission::ViewParams p;
  const Pose2 q{0.0, 0.0, 0.0};
  EXPECT_TRUE(mission::sees(m, p, q, {0.65, 0.0, 0.0}));
  EXPECT_TRUE(mission::sees(m, p, q, {0.45, 0.30, 0.0}));
  EXPECT_FALSE(mission::sees(m, p, q, {0.45, 0.42, 0.0}));  // outside the image
  EXPECT_FALSE(mission::sees(m, p, q, {0.65, 0.30, 0.0}));  // 0.83 m from the camera
  EXPECT_FALSE(mission::sees(m, p, q, {0.05, 0.0, 0.0}));   // under the camera
  EXPECT_FALSE(mission::sees(m, p, q, {-0.5, 0.0, 0.0}));   // behind
  EXPECT_FALSE(mission::sees(m, p, q, {0.80, 0.0, 0.0}));   // 0.83 m from the camera
  // Turned about the midpoint by 180 deg, foot A is 0.3 m back, facing -x: it sees 0.65 m behind that.
  const Pose2 back = turned(q, std::numbers::pi);
  EXPECT_NEAR(back.x, -0.3, 1e-12);
  EXPECT_TRUE(mission::sees(m, p, back, {-0.95, 0.0, 0.0}));
  EXPECT_FALSE(mission::sees(m, p, back, {0.65, 0.0, 0.0}));
  // The frames of a move: one every turn_frame_rad and at the turn's end, then one every frame_every_m.
  const std::vector<Pose2> f = mission::move_frames(m, q, std::numbers::pi / 2, 0.12);
  ASSERT_EQ(f.size(), 5u + 3u);  // 0.35, 0.70, 1.05, 1.40 rad, pi/2; 0.04, 0.08, 0.12 m
  EXPECT_NEAR(f[4].phi, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(f.back().y - f[4].y, 0.12, 1e-9);
}

// A 1.4 x 0.8 m face, foot A where the lane began (its rear 2 cm inside the face's end) and the lane
// driven to the far end: the lane saw the strip ahead of the camera. The moves must then show the
// rest, under and behind the start included, each of them fitting on the face, and every stop must
// leave the way back.
TEST(Views, MovesShowWhatTheLaneDidNotSee) {
  const Rect r{1.4, 0.8};
  mission::ViewModel m = model_on(r);
  mission::ViewParams p;
  p.min_gain = 0.01;  // every move that shows 1 % more (the default, 5 %, stops at 93 % here)
  const double step = p.sample_m;
  std::vector<Eigen::Vector3d> unseen = samples_of(r, step);
  const int samples = static_cast<int>(unseen.size());
  Pose2 q{0.02 + 2 * kHalf + 0.5 * kBodyL, 0.0, 0.0};
  ASSERT_TRUE(feet_fit(r, q));
  std::vector<Pose2> lane{q};
  const double room = m.room_ahead(q);
  for (double s = 0.04; s <= room; s += 0.04) lane.push_back({q.x + s, 0.0, 0.0});
  look(m, p, lane, unseen);
  q = lane.back();
  const double after_lane = 1.0 - static_cast<double>(unseen.size()) / samples;
  EXPECT_LT(after_lane, 0.6);  // the lane alone leaves the start's end unseen
  const Pose2 home = q;
  m.can_return = [&](const Pose2& at) { return std::hypot(at.x - home.x, at.y - home.y) < 1.5; };
  int moves = 0;
  double seconds = 0.0;
  while (moves < p.max_moves && 1.0 - static_cast<double>(unseen.size()) / samples < p.target_seen) {
    const std::optional<mission::ViewMove> v = mission::next_view(unseen, samples, q, m, p);
    if (!v) break;
    ASSERT_TRUE(v->turn == 0.0 || m.turn_fits(q, v->turn));
    const Pose2 t = v->turn != 0.0 ? turned(q, v->turn) : q;
    ASSERT_LE(v->drive, m.room_ahead(t) + 1e-9);
    const std::size_t before = unseen.size();
    std::vector<Pose2> frames = mission::move_frames(m, q, v->turn, v->drive);
    if (v->turn_after != 0.0) {
      ASSERT_TRUE(m.turn_fits(frames.back(), v->turn_after));
      const std::vector<Pose2> after = mission::move_frames(m, frames.back(), v->turn_after, 0.0);
      frames.insert(frames.end(), after.begin(), after.end());
    }
    look(m, p, frames, unseen);
    EXPECT_EQ(static_cast<int>(before - unseen.size()), v->gain);  // the prediction is the truth here
    q = frames.back();
    seconds += v->seconds;
    ++moves;
  }
  const double seen = 1.0 - static_cast<double>(unseen.size()) / samples;
  EXPECT_GE(seen, 0.95) << "after " << moves << " moves, " << seconds << " s";
  EXPECT_LE(seconds, p.budget_s);
}

// On a face too narrow to turn on (0.5 m: the turning robot needs about 0.56 m), only drives ahead
// fit; at the face's end nothing fits, and there is no move.
TEST(Views, NoTurnWhereNoneFits) {
  const Rect r{1.4, 0.5};
  const mission::ViewModel m = model_on(r);
  const mission::ViewParams p;
  const std::vector<Eigen::Vector3d> unseen = samples_of(r, p.sample_m);
  const Pose2 start{0.02 + 2 * kHalf + 0.5 * kBodyL, 0.0, 0.0};
  const std::optional<mission::ViewMove> v = mission::next_view(unseen, static_cast<int>(unseen.size()), start, m, p);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->turn, 0.0);
  EXPECT_GT(v->drive, 0.0);
  const Pose2 end{start.x + m.room_ahead(start), 0.0, 0.0};
  EXPECT_FALSE(mission::next_view(unseen, static_cast<int>(unseen.size()), end, m, p));
  mission::ViewModel incomplete = m;
  incomplete.turned = nullptr;
  EXPECT_THROW(mission::next_view(unseen, 100, start, incomplete, p), core::InputError);
  mission::ViewParams bad;
  bad.sample_m = 0.0;
  EXPECT_THROW(mission::next_view(unseen, 100, start, m, bad), core::ParameterError);
}

// The mobile robot's stances on a 1.0 x 0.4 m face ([-0.5, 0.5] x [-0.2, 0.2]), a 5 cm grid and
// 15 deg headings: both 0.19 x 0.21 m foot bodies inside it, foot B 0.30 m behind foot A. Along +x
// foot A's x lies in [-0.105, 0.405] (foot B's rear and foot A's front inside) and |y| <= 0.095:
// 11 x 3 = 33 stances. Across (90 deg) the 0.49 m long pair does not fit the 0.4 m width.
TEST(Views, StancesKeepBothFeetOnTheFace) {
  const core::Region face{{{-0.5, -0.2}, {0.5, -0.2}, {0.5, 0.2}, {-0.5, 0.2}}, {}};
  const Eigen::Isometry3d T_a_b(Eigen::Translation3d(-0.30, 0, 0) * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  const Eigen::Isometry3d T_world_member(Eigen::Translation3d(1.0, 2.0, 0.3));
  const std::vector<Eigen::Isometry3d> s = mission::stances_on(T_world_member, face, T_a_b, {kBodyL, kBodyW}, 0.05, 15 * std::numbers::pi / 180);
  int along = 0, across = 0;
  for (const Eigen::Isometry3d& T : s) {
    const Eigen::Isometry3d T_member_a = T_world_member.inverse() * T;
    const Eigen::Vector3d x = T_member_a.linear().col(0);
    along += x.x() > 1 - 1e-9;
    across += std::abs(x.x()) < 1e-9;
    for (const Eigen::Isometry3d& foot : {T_member_a, Eigen::Isometry3d(T_member_a * T_a_b)})
      for (double a : {-0.5, 0.5})
        for (double b : {-0.5, 0.5}) EXPECT_TRUE(face.contains((foot * Eigen::Vector3d(a * kBodyL, b * kBodyW, 0)).head<2>()));
  }
  EXPECT_EQ(along, 33);
  EXPECT_EQ(across, 0);
  EXPECT_GT(s.size(), 66u);  // and the other headings that fit (180 deg: 33 more; 15 deg off the axis)
  EXPECT_THROW(mission::stances_on(T_world_member, face, T_a_b, {kBodyL, kBodyW}, 0.0, 0.1), core::ParameterError);
}

// A camera 0.5 m over foot A looking straight down, 100 x 100 px with f = 100 px: it sees the
// plane within 0.25 m of the point under it along x and y, and points within range_m only.
TEST(Views, SeeableIsWhatSomeStanceSees) {
  core::CameraIntrinsics K;
  K.width = K.height = 100;
  K.fx = K.fy = 100;
  K.cx = K.cy = 49.5;
  const Eigen::Isometry3d T_base_camera = core::look_at({0, 0, 0.5}, {0, 0, 0}, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const std::vector<Eigen::Vector3d> pts{{0.2, 0, 0}, {0.3, 0, 0}, {1.2, 0, 0}, {0.1, 0.1, 0}};
  const std::vector<Eigen::Isometry3d> one{Eigen::Isometry3d::Identity()};
  const std::vector<Eigen::Isometry3d> two{Eigen::Isometry3d::Identity(), Eigen::Isometry3d(Eigen::Translation3d(1.0, 0, 0))};
  EXPECT_EQ(mission::seeable(pts, {up, up, up, up}, one, K, T_base_camera, 0.6), (std::vector<char>{1, 0, 0, 1}));
  EXPECT_EQ(mission::seeable(pts, {up, up, up, up}, two, K, T_base_camera, 0.6), (std::vector<char>{1, 0, 1, 1}));
  // 0.2 m to the side is 0.539 m from the camera: out of a 0.52 m range.
  EXPECT_EQ(mission::seeable(pts, {up, up, up, up}, one, K, T_base_camera, 0.52), (std::vector<char>{0, 0, 0, 1}));
  // A face turned away from the camera is not seen from behind.
  EXPECT_EQ(mission::seeable(pts, {-up, up, up, -up}, two, K, T_base_camera, 0.6), (std::vector<char>{0, 0, 1, 0}));
  EXPECT_THROW(mission::seeable(pts, {up}, one, K, T_base_camera, 0.6), core::InputError);
  EXPECT_TRUE(mission::seeable({}, {}, one, K, T_base_camera, 0.6).empty());
}
