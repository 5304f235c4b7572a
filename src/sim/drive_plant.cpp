#include "ara/sim/drive_plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ara::sim {

using control::DriveParams;
using control::Odometry;
using control::Path;
using control::Pose2;
using control::Tracker;
using control::TrackingController;
using control::TrackingParams;
using control::wrap_angle;

DrivePlant::DrivePlant(const DriveParams& params, const Pose2& start, std::uint64_t seed) : p_(params), pose_(start), rng_(seed) {
  p_.validate();
}

void DrivePlant::step(double v_left_cmd, double v_right_cmd, double dt) {
  if (!(dt > 0) || !std::isfinite(v_left_cmd) || !std::isfinite(v_right_cmd)) return;
  const double lim = p_.max_wheel_speed;
  const double a = p_.motor_tau > 0 ? 1.0 - std::exp(-dt / p_.motor_tau) : 1.0;
  v_l_ += a * (std::clamp(v_left_cmd, -lim, lim) - v_l_);
  v_r_ += a * (std::clamp(v_right_cmd, -lim, lim) - v_r_);
  std::normal_distribution<double> slip(p_.slip_mean, p_.slip_sigma), gyro_noise(0.0, p_.gyro_noise);
  // The wheels turn by their speed; the ground moves a little less (slip).
  const double roll_l = v_l_ * dt, roll_r = v_r_ * dt;
  const double d_l = roll_l * (1.0 - std::clamp(slip(rng_), 0.0, 0.5));
  const double d_r = roll_r * (1.0 - std::clamp(slip(rng_), 0.0, 0.5));
  const double d = 0.5 * (d_l + d_r), dphi = (d_r - d_l) / p_.track;
  pose_.x += d * std::cos(pose_.phi + 0.5 * dphi);
  pose_.y += d * std::sin(pose_.phi + 0.5 * dphi);
  pose_.phi = wrap_angle(pose_.phi + dphi);
  angle_l_ += roll_l / p_.wheel_radius;
  angle_r_ += roll_r / p_.wheel_radius;
  const double per_rad = p_.encoder_ticks / (2.0 * std::numbers::pi);
  ticks_l_ = static_cast<long>(std::floor(angle_l_ * per_rad));
  ticks_r_ = static_cast<long>(std::floor(angle_r_ * per_rad));
  gyro_ = dphi / dt + p_.gyro_bias + gyro_noise(rng_);
}

TrackingResult simulate_tracking(const Path& path, const std::string& path_name, Tracker tracker, std::uint64_t seed,
                                 const TrackingParams& tp, const DriveParams& drive) {
  TrackingController controller(path, tracker, tp, drive);
  const Eigen::Vector2d t0 = path.tangent_at(0);
  const Pose2 start{path.points().front().x(), path.points().front().y(), std::atan2(t0.y(), t0.x())};
  DrivePlant plant(drive, start, seed);
  Odometry odometry(drive, start);
  TrackingResult out;
  out.path = path_name;
  out.controller = to_string(tracker);
  const double dt = 1.0 / tp.rate_hz;
  out.samples.reserve(static_cast<std::size_t>((path.length() / tp.speed + 10.0) * tp.rate_hz) + 1);
  std::size_t hint_true = 0, n = 0;
  double sum2 = 0, sum_h2 = 0;
  for (double t = 0; t < tp.timeout_s; t += dt) {
    double v_l = 0, v_r = 0;
    controller.step(odometry.pose(), t, dt, v_l, v_r);
    plant.step(v_l, v_r, dt);
    odometry.update(plant.ticks_left(), plant.ticks_right(), plant.gyro(), dt);
    // Measured against the truth: distance to the path and heading against its tangent.
    const Pose2& truth = plant.truth();
    double lateral = 0;
    const double s_true = path.project({truth.x, truth.y}, hint_true, &lateral);
    const Eigen::Vector2d tan = path.tangent_at(s_true);
    const double heading_error = wrap_angle(truth.phi - std::atan2(tan.y(), tan.x()));
    const Pose2 est = odometry.pose();
    out.samples.push_back({t + dt, truth.x, truth.y, truth.phi, est.x, est.y, lateral, heading_error});
    sum2 += lateral * lateral;
    sum_h2 += heading_error * heading_error;
    out.max_mm = std::max(out.max_mm, 1000 * std::abs(lateral));
    ++n;
    if (controller.done(est, t)) {
      out.completed = true;
      out.time_s = t + dt;
      break;
    }
  }
  if (!out.completed) out.time_s = tp.timeout_s;
  out.rms_mm = 1000 * std::sqrt(sum2 / std::max<std::size_t>(1, n));
  out.heading_rms_deg = std::sqrt(sum_h2 / std::max<std::size_t>(1, n)) * 180 / std::numbers::pi;
  const Pose2 est = odometry.pose(), truth = plant.truth();
  out.odometry_error_mm = 1000 * std::hypot(est.x - truth.x, est.y - truth.y);
  return out;
}

}  // namespace ara::sim
