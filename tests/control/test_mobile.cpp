#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "ara/control/coverage.hpp"
#include "ara/control/mobile.hpp"
#include "ara/core/error.hpp"
#include "ara/sim/drive_plant.hpp"

using namespace ara;
using namespace ara::control;
using namespace ara::sim;  // the drive plant and the tracking runner

TEST(Path, ArcLengthAndProjection) {
  const Path arc = make_path("arc");
  EXPECT_NEAR(arc.length(), 0.3 * std::numbers::pi / 2, 1e-4);
  const Eigen::Vector2d end = arc.point_at(arc.length());
  EXPECT_NEAR((end - Eigen::Vector2d(0.3, 0.3)).norm(), 0, 1e-9);
  std::size_t hint = 0;
  double lateral = 0;
  // A point 1 cm inside the arc (towards its centre, i.e. left of the path).
  const double s = arc.project(Eigen::Vector2d(0, 0.3) + 0.29 * Eigen::Vector2d(std::cos(-0.5), std::sin(-0.5)), hint, &lateral);
  EXPECT_NEAR(lateral, 0.01, 1e-4);
  EXPECT_NEAR(s, 0.3 * (std::numbers::pi / 2 - 0.5), 1e-3);
  EXPECT_THROW(make_path("zigzag"), core::InputError);
  EXPECT_THROW(Path({{0, 0}}), core::InputError);
}

TEST(Odometry, FusesEncodersAndGyroAgainstSlipAndBias) {
  // Drive a 1 m-radius circle for 60 s with slip and a gyro bias; the EKF's heading and position
  // must beat encoders alone, and the bias estimate converge to the true one.
  DriveParams d;
  d.gyro_bias = 0.01;
  d.slip_sigma = 0.01;
  DrivePlant plant(d, {}, 3);
  Odometry ekf(d, {});
  Pose2 enc;  // encoders only
  long last_l = 0, last_r = 0;
  const double per_tick = 2 * std::numbers::pi * d.wheel_radius / d.encoder_ticks;
  for (int i = 0; i < 6000; ++i) {
    double vl = 0, vr = 0;
    mix(0.05, 0.05, d, vl, vr);  // radius 1 m
    plant.step(vl, vr, 0.01);
    ekf.update(plant.ticks_left(), plant.ticks_right(), plant.gyro(), 0.01);
    const double dl = (plant.ticks_left() - last_l) * per_tick, dr = (plant.ticks_right() - last_r) * per_tick;
    last_l = plant.ticks_left(), last_r = plant.ticks_right();
    const double dphi = (dr - dl) / d.track;
    enc.x += 0.5 * (dl + dr) * std::cos(enc.phi + dphi / 2);
    enc.y += 0.5 * (dl + dr) * std::sin(enc.phi + dphi / 2);
    enc.phi += dphi;
  }
  SCOPED_TRACE("seed 3");
  const Pose2& t = plant.truth();
  const double ekf_err = std::hypot(ekf.pose().x - t.x, ekf.pose().y - t.y);
  const double enc_err = std::hypot(enc.x - t.x, enc.y - t.y);
  const double ekf_heading = std::abs(std::remainder(ekf.pose().phi - t.phi, 2 * std::numbers::pi));
  const double enc_heading = std::abs(std::remainder(enc.phi - t.phi, 2 * std::numbers::pi));
  EXPECT_NEAR(ekf.gyro_bias(), 0.01, 0.002);
  EXPECT_LT(ekf_heading, enc_heading);
  EXPECT_LT(ekf_err, enc_err);
  EXPECT_LT(ekf_err, 0.05);  // 3 m driven with 1 % slip noise
}

// A turn in place that skids: the wheels turn three times as far as the body (which the gyro
// measures). The bias learnt at rest must survive it (the skid's encoder rate is gated out), the
// heading follow the gyro, and reset_pose keep the bias while move_by adds the skid's displacement.
TEST(Odometry, ASkiddingTurnDoesNotCorruptTheGyroBias) {
  DriveParams d;
  Odometry ekf(d, {});
  const double bias = 0.004, per_tick = 2 * std::numbers::pi * d.wheel_radius / d.encoder_ticks;
  for (int i = 0; i < 200; ++i) ekf.update(0, 0, bias, 0.01);  // 2 s at rest
  EXPECT_NEAR(ekf.gyro_bias(), bias, 2e-4);
  const double rate = 0.2;  // rad/s, the body's; the wheels say 0.6
  double wheel = 0;
  for (int i = 1; i <= 1000; ++i) {  // 10 s: 2 rad
    wheel += 3 * rate * 0.01 * d.track / 2;
    const long t = std::lround(wheel / per_tick);
    ekf.update(-t, t, rate + bias, 0.01);
  }
  EXPECT_NEAR(ekf.gyro_bias(), bias, 2e-4);
  EXPECT_NEAR(std::remainder(ekf.pose().phi - 2.0, 2 * std::numbers::pi), 0.0, 0.01);
  ekf.move_by(0.1, -0.05, 0.01);
  EXPECT_NEAR(ekf.pose().x, 0.1, 1e-9);
  EXPECT_NEAR(ekf.pose().y, -0.05, 1e-9);
  EXPECT_GT(ekf.covariance()(0, 0), 0.9e-4);
  ekf.reset_pose({1.0, 2.0, 0.5});
  EXPECT_NEAR(ekf.pose().x, 1.0, 1e-12);
  EXPECT_NEAR(ekf.pose().phi, 0.5, 1e-12);
  EXPECT_NEAR(ekf.gyro_bias(), bias, 2e-4);
  EXPECT_LT(ekf.covariance()(0, 0), 1e-7);
}

// A reset states how well the new pose is known, and a fix then moves the estimate by the Kalman
// share of its offset: a start known to 5 mm takes 61 % of a 4 mm marker's 10 mm offset; one
// known to the default 0.1 mm hardly moves (the reset of every start and landing until 2026-12-22).
TEST(Odometry, AResetStatesHowWellThePoseIsKnown) {
  DriveParams d;
  Odometry known(d, {}), sure(d, {});
  known.reset_pose({1.0, 2.0, 0.3}, 0.005, 0.01);
  sure.reset_pose({1.0, 2.0, 0.3});
  EXPECT_NEAR(known.covariance()(0, 0), 25e-6, 1e-12);
  EXPECT_NEAR(known.covariance()(2, 2), 1e-4, 1e-12);
  const double bias_var = known.covariance()(3, 3);
  for (Odometry* o : {&known, &sure}) o->correct({1.01, 2.0, 0.3}, 0.004, 0.01);
  EXPECT_NEAR(known.pose().x - 1.0, 0.01 * 25.0 / (25.0 + 16.0), 1e-6);
  EXPECT_LT(sure.pose().x - 1.0, 1e-5);
  EXPECT_EQ(known.covariance()(3, 3), bias_var) << "the bias's variance stays";
  // Not finite or below the floor: the floor (0.1 mm, 1e-4 rad).
  Odometry odd(d, {});
  odd.reset_pose({}, std::nan(""), -1.0);
  EXPECT_NEAR(odd.covariance()(0, 0), 1e-8, 1e-15);
  EXPECT_NEAR(odd.covariance()(2, 2), 1e-8, 1e-15);
}

// At rest, the simulation's gyro (0.003 rad/s bias, 0.002 rad/s white noise per 50 Hz sample): one
// second of still() learns the bias to its noise over 50 samples (0.00028 rad/s), within 0.001 on
// every seed, and holds the heading where update() integrates the gyro's noise into it.
TEST(Odometry, AtRestTheGyroLearnsItsBias) {
  DriveParams d;
  const double bias = 0.003;
  double worst = 0.0;
  for (int seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, d.gyro_noise);
    Odometry a(d, {});
    for (int i = 0; i < 50; ++i) a.still(bias + noise(rng), 0.02);
    worst = std::max(worst, std::abs(a.gyro_bias() - bias));
    EXPECT_EQ(a.pose().phi, 0.0);
    EXPECT_LT(a.covariance()(3, 3), 1e-7);
  }
  EXPECT_LT(worst, 0.001);
  Odometry bad(d, {});
  bad.still(std::nan(""), 0.02);
  bad.still(0.1, 0.0);
  EXPECT_EQ(bad.gyro_bias(), 0.0);
}

TEST(Tracking, EveryPathWithinFiveMillimetresRms) {
  for (const char* name : {"straight", "arc", "s-curve", "lawnmower"})
    for (Tracker tr : {Tracker::mixed_pid, Tracker::kanayama}) {
      const TrackingResult r = simulate_tracking(make_path(name), name, tr, 5);
      SCOPED_TRACE(testing::Message() << name << " " << to_string(tr) << " seed 5");
      EXPECT_TRUE(r.completed);
      EXPECT_LE(r.rms_mm, 5.0);
      EXPECT_LE(r.max_mm, 15.0);
      EXPECT_NEAR(r.time_s, make_path(name).length() / 0.05, 3.0);
    }
}

TEST(Tracking, RecoversFromAnOffsetStartAndRejectsBadParameters) {
  // Disturbed plant (more slip): still completes.
  DriveParams d;
  d.slip_sigma = 0.02;
  const TrackingResult r = simulate_tracking(make_path("s-curve"), "s-curve", Tracker::kanayama, 2, TrackingParams{}, d);
  EXPECT_TRUE(r.completed);
  TrackingParams bad;
  bad.speed = -0.05;
  EXPECT_THROW(simulate_tracking(make_path("arc"), "arc", Tracker::kanayama, 1, bad), core::ParameterError);
  EXPECT_THROW(tracker_from_string("pure-pursuit"), core::InputError);
}

TEST(Mixer, KeepsCurvatureWhenSaturating) {
  DriveParams d;
  double l = 0, r = 0;
  mix(0.3, 1.0, d, l, r);  // beyond the wheels' limit
  EXPECT_LE(std::max(std::abs(l), std::abs(r)), d.max_wheel_speed + 1e-12);
  const double v = 0.5 * (l + r), w = (r - l) / d.track;
  EXPECT_NEAR(w / v, 1.0 / 0.3, 1e-9);  // same curvature as commanded
}

TEST(Coverage, LanesStayAMarginFromEdgesAndHolesAndCoverTheRest) {
  core::Region plate;
  plate.outline = {{0, 0}, {1.2, 0}, {1.2, 0.8}, {0, 0.8}};
  plate.holes = {{{0.5, 0.3}, {0.7, 0.3}, {0.7, 0.5}, {0.5, 0.5}}};
  CoverageParams p;
  const auto lanes = coverage_lanes(plate, p);
  ASSERT_FALSE(lanes.empty());
  for (const auto& lane : lanes)
    for (const auto& q : lane) {
      ASSERT_TRUE(plate.contains(q));
      ASSERT_GE(plate.distance_to_boundary(q), p.margin - 1e-9);
    }
  // Lanes are spaced by the footprint less the overlap, and alternate in direction.
  std::vector<double> ys;
  for (const auto& lane : lanes) ys.push_back(lane.front().y());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }), ys.end());
  for (std::size_t i = 1; i < ys.size(); ++i) EXPECT_NEAR(ys[i] - ys[i - 1], p.spacing(), 1e-9);
  // The hole splits each lane in two; the next scan line's lanes run the other way.
  std::size_t next = 1;
  while (next < lanes.size() && std::abs(lanes[next].front().y() - lanes[0].front().y()) < 1e-9) ++next;
  ASSERT_LT(next, lanes.size());
  EXPECT_EQ(next, 2u);
  EXPECT_LT((lanes[0].back().x() - lanes[0].front().x()) * (lanes[next].back().x() - lanes[next].front().x()), 0.0);
  // Every point of the safe band is within half a spacing of a lane (coverage) — sampled.
  for (double x = p.margin; x <= 1.2 - p.margin; x += 0.02)
    for (double y = p.margin; y <= 0.8 - p.margin; y += 0.02) {
      const Eigen::Vector2d q(x, y);
      if (plate.distance_to_boundary(q) < p.margin + 0.01) continue;
      double best = 1e9;
      for (const auto& lane : lanes)
        for (const auto& l : lane) best = std::min(best, (l - q).norm());
      EXPECT_LE(best, p.spacing() / 2 + 0.006) << q.transpose();
    }
  // A region narrower than two margins has no lane.
  core::Region strip;
  strip.outline = {{0, 0}, {1, 0}, {1, 0.3}, {0, 0.3}};
  EXPECT_TRUE(coverage_lanes(strip, p).empty());
  p.overlap = 1.5;
  EXPECT_THROW(coverage_lanes(plate, p), core::ParameterError);
}

TEST(Drive, TheDefaultsAreTheRobotFilesWheels) {
  // One source for the wheels: config/robot.yaml. The in-code defaults must agree with it, and
  // set_wheels takes any other robot file's.
  const core::RobotFacts f = core::load_robot_facts(std::string(ARA_SOURCE_DIR) + "/config/robot.yaml");
  const control::DriveParams defaults;
  control::DriveParams p;
  p.wheel_radius = p.track = p.max_wheel_speed = 1.0;
  p.encoder_ticks = 1;
  p.set_wheels(f.wheels);
  EXPECT_DOUBLE_EQ(p.wheel_radius, defaults.wheel_radius);
  EXPECT_DOUBLE_EQ(p.track, defaults.track);
  EXPECT_DOUBLE_EQ(p.max_wheel_speed, defaults.max_wheel_speed);
  EXPECT_EQ(p.encoder_ticks, defaults.encoder_ticks);
  core::WheelFacts bad = f.wheels;
  bad.radius = -0.01;
  EXPECT_THROW(p.set_wheels(bad), core::ParameterError);
}
