#pragma once
// The simulated drive (paper section III-C): the true robot on its wheels (slip, motor lag) with
// its sensors (wheel encoders, a gyro), and a runner that drives a path with a tracking law of
// control::TrackingController, feedback from control::Odometry, measured against the truth.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "ara/control/mobile.hpp"
#include "ara/control/path.hpp"

namespace ara::sim {

/// The true robot and its sensors, stepped at a fixed rate; seeded.
class DrivePlant {
 public:
  DrivePlant(const control::DriveParams& params, const control::Pose2& start, std::uint64_t seed);
  /// Applies wheel-speed commands (m/s at the rim) for dt; returns nothing, updates the sensors.
  void step(double v_left_cmd, double v_right_cmd, double dt);
  const control::Pose2& truth() const { return pose_; }
  /// Encoder counts since start (left, right) and the gyro's last reading (rad/s).
  long ticks_left() const { return ticks_l_; }
  long ticks_right() const { return ticks_r_; }
  double gyro() const { return gyro_; }

 private:
  control::DriveParams p_;
  control::Pose2 pose_;
  double v_l_ = 0, v_r_ = 0;          // actual wheel rim speeds
  double angle_l_ = 0, angle_r_ = 0;  // wheel angles (rad)
  long ticks_l_ = 0, ticks_r_ = 0;
  double gyro_ = 0;
  std::mt19937_64 rng_;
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
TrackingResult simulate_tracking(const control::Path& path, const std::string& path_name, control::Tracker tracker,
                                 std::uint64_t seed, const control::TrackingParams& params = {},
                                 const control::DriveParams& drive = {});

}  // namespace ara::sim
