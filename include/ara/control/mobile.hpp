#pragma once
// The mobile transformation (paper section III-C): the feet's wheels as a differential drive,
// odometry fusing its sensors (wheel encoders, a gyro) in an EKF, and the two tracking laws. The
// simulated drive and the tracking runner are in ara/sim/drive_plant.hpp.
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "ara/control/path.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/control/pid.hpp"

namespace ara::control {

/// Pose on the surface plane: x, y (m), heading phi (rad).
struct Pose2 {
  double x = 0, y = 0, phi = 0;
};

/// An angle (rad) wrapped to [-pi, pi].
inline double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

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
  /// The wheels' facts of config/robot.yaml (radius, track, speed limit, encoder); validates.
  void set_wheels(const core::WheelFacts& wheels);
};

/// EKF on (x, y, phi, gyro bias): predicts with the encoders' distance and the gyro's rate, and
/// corrects the bias with the encoders' rate (noisy with slip, but unbiased).
class Odometry {
 public:
  Odometry(const DriveParams& params, const Pose2& start);
  /// A new origin (the pose known exactly, e.g. after a jump): the pose is set and its covariance
  /// cleared; the gyro bias learnt so far, and its variance, are kept.
  void reset_pose(const Pose2& start);
  /// One step from the encoder counts and the gyro reading; no allocation.
  void update(long ticks_left, long ticks_right, double gyro, double dt);
  /// The encoders' counts now, so that the next update() counts from them (after a reset or when
  /// the counters did not start at zero); no motion is integrated.
  void set_ticks(long ticks_left, long ticks_right) { last_l_ = ticks_left, last_r_ = ticks_right; }
  /// A Kalman update with an absolute pose (a marker fix) of standard deviations sigma_xy (m) and
  /// sigma_phi (rad); ignored when not finite. No allocation.
  void correct(const Pose2& measured, double sigma_xy, double sigma_phi);
  /// A displacement the encoders did not see (a skid-steered turn about a point other than foot A's
  /// axle), known to sigma_m (m, each axis): added to the position and its covariance. Ignored when not finite.
  void move_by(double dx, double dy, double sigma_m);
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

}  // namespace ara::control
