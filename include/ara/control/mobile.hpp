#pragma once
// The mobile transformation (paper section III-C): the feet's wheels as a differential drive, its
// sensors (wheel encoders, a gyro), odometry fusing them (an EKF), and the two tracking laws.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ara/control/path.hpp"
#include "ara/control/pid.hpp"

namespace ara::control {

/// Pose on the surface plane: x, y (m), heading phi (rad).
struct Pose2 {
  double x = 0, y = 0, phi = 0;
};

/// Our choices for the wheels (stated here, the paper leaves them out).
struct DriveParams {
  double wheel_radius = 0.025;    // m
  double track = 0.23;            // m, between the left and right wheels (the foot is 0.21 m wide)
  double max_wheel_speed = 0.15;  // m/s at the rim
  double motor_tau = 0.04;        // s, first-order lag from commanded to actual wheel speed
  int encoder_ticks = 4096;       // per wheel revolution
  double slip_mean = 0.003;       // fraction of the wheel's travel lost to slip (each wheel, on steel with magnets)
  double slip_sigma = 0.003;      // its per-step variation
  double gyro_noise = 0.002;      // rad/s, white, per sample
  double gyro_bias = 0.003;       // rad/s, constant (unknown to the estimator)
  void validate() const;
};

/// The true robot and its sensors, stepped at a fixed rate; seeded.
class DrivePlant {
 public:
  DrivePlant(const DriveParams& params, const Pose2& start, std::uint64_t seed);
  /// Applies wheel-speed commands (m/s at the rim) for dt; returns nothing, updates the sensors.
  void step(double v_left_cmd, double v_right_cmd, double dt);
  const Pose2& truth() const { return pose_; }
  /// Encoder counts since start (left, right) and the gyro's last reading (rad/s).
  long ticks_left() const { return ticks_l_; }
  long ticks_right() const { return ticks_r_; }
  double gyro() const { return gyro_; }

 private:
  DriveParams p_;
  Pose2 pose_;
  double v_l_ = 0, v_r_ = 0;          // actual wheel rim speeds
  double angle_l_ = 0, angle_r_ = 0;  // wheel angles (rad)
  long ticks_l_ = 0, ticks_r_ = 0;
  double gyro_ = 0;
  std::mt19937_64 rng_;
};

/// EKF on (x, y, phi, gyro bias): predicts with the encoders' distance and the gyro's rate, and
/// corrects the bias with the encoders' rate (noisy with slip, but unbiased).
class Odometry {
 public:
  Odometry(const DriveParams& params, const Pose2& start);
  /// One step from the encoder counts and the gyro reading; no allocation.
  void update(long ticks_left, long ticks_right, double gyro, double dt);
  Pose2 pose() const { return {x_[0], x_[1], x_[2]}; }
  double gyro_bias() const { return x_[3]; }
  const Eigen::Matrix4d& covariance() const { return P_; }

 private:
  DriveParams p_;
  Eigen::Vector4d x_;
  Eigen::Matrix4d P_;
  long last_l_ = 0, last_r_ = 0;
};

/// Wheel commands from body velocities, both scaled down together when one would exceed the limit
/// (the mixer): keeps the curvature.
void mix(double v, double omega, const DriveParams& params, double& v_left, double& v_right);

enum class Tracker { mixed_pid, kanayama };
const char* to_string(Tracker t);
Tracker tracker_from_string(const std::string& name);  // throws InputError

struct TrackingParams {
  double speed = 0.05;          // m/s, v_r
  double rate_hz = 100.0;       // control rate
  double lookahead = 0.03;      // m, mixed PID: the heading loop aims at the path point this far ahead
  PidGains distance_pid{1.5, 0.2, 0.0, -0.1, 0.1, 0.0, 1.0};   // mixed PID loop 1: along-track error (m) -> m/s
  PidGains heading_pid{6.0, 0.5, 0.3, -2.0, 2.0, 0.05, 1.0};   // loop 2: heading error (rad) -> rad/s
  double k_x = 2.0;             // 1/s, Kanayama
  double k_y = 1600.0;          // 1/m^2 (omega_n = v_r sqrt(k_y) = 2 rad/s)
  double k_theta = 80.0;        // 1/m (damping 1)
  double timeout_s = 120.0;
  void validate() const;
};

/// One tracking law on one path: wheel commands from the pose estimate; no allocation, no throw.
class TrackingController {
 public:
  TrackingController(const Path& path, Tracker tracker, const TrackingParams& params = {}, const DriveParams& drive = {});
  /// Wheel commands (m/s) at time t (s since the start) for the estimated pose, the loops stepped by dt.
  void step(const Pose2& estimate, double t, double dt, double& v_left, double& v_right);
  /// True once the reference has reached the path's end and the estimate is within 5 mm of it.
  bool done(const Pose2& estimate, double t) const;

 private:
  const Path& path_;
  Tracker tracker_;
  TrackingParams p_;
  DriveParams drive_;
  Pid distance_loop_, heading_loop_;
  std::size_t hint_ = 0;
};

struct TrackingSample {
  double t, x, y, phi, x_est, y_est, cross_track, heading_error;
};

struct TrackingResult {
  std::string path, controller;
  double rms_mm = 0, max_mm = 0, heading_rms_deg = 0, time_s = 0;
  bool completed = false;
  double odometry_error_mm = 0;  // at the end, |estimate - truth|
  std::vector<TrackingSample> samples;
};

/// Drives `path` with the chosen law on the plant, feedback from the odometry (noise on), and
/// measures against the true pose: cross-track (distance to the path), heading error, time.
TrackingResult simulate_tracking(const Path& path, const std::string& path_name, Tracker tracker, std::uint64_t seed,
                                 const TrackingParams& params = {}, const DriveParams& drive = {});

}  // namespace ara::control
