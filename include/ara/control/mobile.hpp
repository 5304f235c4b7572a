#pragma once
// The mobile transformation (paper section III-C): the feet's wheels as a differential drive,
// odometry fusing its sensors (wheel encoders, a gyro) in an EKF, and the two tracking laws. The
// simulated drive and the tracking runner are in ara/sim/drive_plant.hpp.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ara/control/path.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/control/pid.hpp"
#include "ara/core/params.hpp"

namespace ara::control {

/// Pose on the surface plane: x, y (m), heading phi (rad).
struct Pose2 {
  double x = 0, y = 0, phi = 0;
};

/// An angle (rad) wrapped to [-pi, pi].
inline double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

/// Our choices for the wheels (stated here, the paper leaves them out).
struct DriveParams {
  // The wheels' facts: set_wheels() from config/robot.yaml, so not in visit().
  double wheel_radius = 0.025;    // m
  double track = 0.23;            // m, between the left and right wheels (the foot is 0.21 m wide)
  double max_wheel_speed = 0.15;  // m/s at the rim
  int encoder_ticks = 4096;       // per wheel revolution
  double motor_tau = 0.04;
  double slip_mean = 0.003;
  double slip_sigma = 0.003;
  double gyro_noise = 0.002;
  double gyro_bias = 0.003;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, motor_tau, "s", "first-order lag from commanded to actual wheel speed");
    ARA_PARAM(v, slip_mean, "", "fraction of the wheel's travel lost to slip (each wheel, on steel with magnets)");
    ARA_PARAM(v, slip_sigma, "", "its per-step variation");
    ARA_PARAM(v, gyro_noise, "rad/s", "white, per sample");
    ARA_PARAM(v, gyro_bias, "rad/s", "constant (unknown to the estimator)");
  }

  void validate() const;
  /// The wheels' facts of config/robot.yaml (radius, track, speed limit, encoder); validates.
  void set_wheels(const core::WheelFacts& wheels);
};

/// EKF on (x, y, phi, gyro bias): predicts with the encoders' distance and the gyro's rate, and
/// corrects the bias with the encoders' rate (noisy with slip, but unbiased).
class Odometry {
 public:
  Odometry(const DriveParams& params, const Pose2& start);
  /// A new origin (a start, a jump's landing): the pose is set, known to sigma_xy (m, each axis) and
  /// sigma_phi (rad), at least 0.1 mm and 1e-4 rad (the default); the gyro's bias and its variance
  /// stay. Until 2026-12-22 every reset made the pose known to 0.1 mm, and the fixes after it hardly
  /// moved it (a marker's 4 mm against 0.1 mm: 0.06 % of its offset).
  void reset_pose(const Pose2& start, double sigma_xy = 1e-4, double sigma_phi = 1e-4);
  /// One step from the encoder counts and the gyro reading; no allocation.
  void update(long ticks_left, long ticks_right, double gyro, double dt);
  /// The encoders' counts now, so that the next update() counts from them (after a reset or when
  /// the counters did not start at zero); no motion is integrated.
  void set_ticks(long ticks_left, long ticks_right) { last_l_ = ticks_left, last_r_ = ticks_right; }
  /// One step of a turn in place whose translation comes from elsewhere (move_by: the turn's
  /// geometry): the heading from the gyro as update() has it; the encoders' counts are taken in but
  /// neither their distance nor their turn rate is used (the wheels skid, turning about three times
  /// the body, and left and right differ by what the skid takes: counted as distance, they drew a
  /// circle of 35 mm radius in a simulated survey turn). No allocation.
  void turn_in_place(long ticks_left, long ticks_right, double gyro, double dt);
  /// One step at rest (wheels stopped, the feet held by their magnets): nothing moves, and the
  /// gyro's reading is its bias plus noise, a zero-velocity update of the bias with the gyro's own
  /// noise. The encoders cannot do that as well: one tick per step is far more than the bias.
  void still(double gyro, double dt);
  /// A Kalman update with an absolute pose (a marker fix) of standard deviations sigma_xy (m) and
  /// sigma_phi (rad); ignored when not finite. No allocation.
  void correct(const Pose2& measured, double sigma_xy, double sigma_phi);
  /// A Kalman update with a pose known only along some combinations of (x, y, phi): for each row h,
  /// h . (pose - measured) ~ N(0, sigma^2) (an edge match: two parallel edges fix the heading and
  /// the offset across them, not the position along them). Rows are applied one after another, so
  /// they should be independent (edge_matcher's are); a row or sigma that is not finite and positive
  /// is skipped. No allocation.
  void correct_along(const Pose2& measured, const std::vector<Eigen::Vector3d>& rows, const std::vector<double>& sigmas);
  /// A displacement the encoders did not see (a skid-steered turn about a point other than foot A's
  /// axle), known to sigma_m (m, each axis): added to the position and its covariance. Ignored when not finite.
  void move_by(double dx, double dy, double sigma_m);
  Pose2 pose() const { return {x_[0], x_[1], x_[2]}; }
  double gyro_bias() const { return x_[3]; }
  const Eigen::Matrix4d& covariance() const { return P_; }

 private:
  void predict(double d, double sd, double gyro, double dt);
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
  double speed = 0.05;
  double rate_hz = 100.0;
  double lookahead = 0.03;
  PidGains distance_pid{/*kp*/ 1.5, /*ki*/ 0.2, /*kd*/ 0.0, /*output_min*/ -0.1, /*output_max*/ 0.1};
  PidGains heading_pid{/*kp*/ 6.0, /*ki*/ 0.5, /*kd*/ 0.3, /*output_min*/ -2.0, /*output_max*/ 2.0, /*derivative_tau*/ 0.05};
  double k_x = 2.0;
  double k_y = 1600.0;
  double k_theta = 80.0;
  double timeout_s = 120.0;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, speed, "m/s", "v_r");
    ARA_PARAM(v, rate_hz, "Hz", "control rate");
    ARA_PARAM(v, lookahead, "m", "mixed PID: the heading loop aims at the path point this far ahead");
    ARA_PARAM(v, distance_pid, "", "mixed PID loop 1: along-track error (m) -> m/s");
    ARA_PARAM(v, heading_pid, "", "loop 2: heading error (rad) -> rad/s");
    ARA_PARAM(v, k_x, "1/s", "Kanayama");
    ARA_PARAM(v, k_y, "1/m^2", "(omega_n = v_r sqrt(k_y) = 2 rad/s)");
    ARA_PARAM(v, k_theta, "1/m", "damping 1");
    ARA_PARAM(v, timeout_s, "s", "");
  }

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
