#include "ara/control/mobile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::control {

namespace {
constexpr double kBiasDrift = 1e-10;  // rad^2/s^3: the gyro's bias drifts slowly, if at all
}  // namespace
void DriveParams::validate() const {
  core::require_positive("drive.wheel_radius", wheel_radius);
  core::require_positive("drive.track", track);
  core::require_positive("drive.max_wheel_speed", max_wheel_speed);
  core::require_non_negative("drive.motor_tau", motor_tau);
  core::require_in_range("drive.encoder_ticks", encoder_ticks, 1, 1e9);
  core::require_in_range("drive.slip_mean", slip_mean, 0.0, 0.5);
  core::require_non_negative("drive.slip_sigma", slip_sigma);
  core::require_non_negative("drive.gyro_noise", gyro_noise);
  core::require_finite("drive.gyro_bias", gyro_bias);
}

void DriveParams::set_wheels(const core::WheelFacts& w) {
  wheel_radius = w.radius;
  track = w.track;
  max_wheel_speed = w.max_speed;
  encoder_ticks = w.encoder_ticks;
  validate();
}

Odometry::Odometry(const DriveParams& params, const Pose2& start) : p_(params) {
  p_.validate();
  x_ << start.x, start.y, start.phi, 0.0;
  P_ = Eigen::Vector4d(1e-8, 1e-8, 1e-8, 1e-4).asDiagonal();  // the start is known; the bias is not
}

void Odometry::reset_pose(const Pose2& start, double sigma_xy, double sigma_phi) {
  x_.head<3>() << start.x, start.y, start.phi;
  const double bias_var = P_(3, 3);
  const double sxy = std::isfinite(sigma_xy) ? std::max(sigma_xy, 1e-4) : 1e-4, sphi = std::isfinite(sigma_phi) ? std::max(sigma_phi, 1e-4) : 1e-4;
  P_ = Eigen::Vector4d(sxy * sxy, sxy * sxy, sphi * sphi, bias_var).asDiagonal();
}

void Odometry::still(double gyro, double dt) {
  if (!(dt > 0) || !std::isfinite(gyro)) return;
  P_(3, 3) += kBiasDrift * dt;
  const double S = P_(3, 3) + p_.gyro_noise * p_.gyro_noise;
  const Eigen::Vector4d K = P_.col(3) / S;
  x_ += K * (gyro - x_[3]);
  x_[2] = wrap_angle(x_[2]);
  P_ -= K * P_.row(3);
}

void Odometry::correct(const Pose2& z, double sigma_xy, double sigma_phi) {
  if (!std::isfinite(z.x) || !std::isfinite(z.y) || !std::isfinite(z.phi) || !(sigma_xy > 0) || !(sigma_phi > 0)) return;
  Eigen::Matrix<double, 3, 4> H = Eigen::Matrix<double, 3, 4>::Zero();
  H.leftCols<3>().setIdentity();
  const Eigen::Vector3d r(z.x - x_[0], z.y - x_[1], wrap_angle(z.phi - x_[2]));
  const Eigen::Matrix3d R = Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_phi * sigma_phi).asDiagonal();
  const Eigen::Matrix3d S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 4, 3> K = P_ * H.transpose() * S.inverse();
  x_ += K * r;
  x_[2] = wrap_angle(x_[2]);
  P_ = (Eigen::Matrix4d::Identity() - K * H) * P_;
}

// Predict: distance d along the mean heading (its standard deviation sd), the turn from the gyro
// less its estimated bias.
void Odometry::predict(double d, double sd, double gyro, double dt) {
  const double dphi = (gyro - x_[3]) * dt;
  const double phi_m = x_[2] + 0.5 * dphi;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = -d * std::sin(phi_m);
  F(1, 2) = d * std::cos(phi_m);
  F(0, 3) = 0.5 * dt * d * std::sin(phi_m);
  F(1, 3) = -0.5 * dt * d * std::cos(phi_m);
  F(2, 3) = -dt;
  x_[0] += d * std::cos(phi_m);
  x_[1] += d * std::sin(phi_m);
  x_[2] = wrap_angle(x_[2] + dphi);
  const double sg = p_.gyro_noise * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = sd * sd;
  Q(2, 2) = sg * sg;
  Q(3, 3) = kBiasDrift * dt;
  P_ = F * P_ * F.transpose() + Q;
}

void Odometry::turn_in_place(long ticks_left, long ticks_right, double gyro, double dt) {
  if (!(dt > 0) || !std::isfinite(gyro)) return;
  last_l_ = ticks_left, last_r_ = ticks_right;
  predict(0.0, 0.0, gyro, dt);
}

void Odometry::correct_along(const Pose2& z, const std::vector<Eigen::Vector3d>& rows, const std::vector<double>& sigmas) {
  if (!std::isfinite(z.x) || !std::isfinite(z.y) || !std::isfinite(z.phi)) return;
  for (std::size_t k = 0; k < rows.size() && k < sigmas.size(); ++k) {
    if (!rows[k].allFinite() || !(sigmas[k] > 0) || !std::isfinite(sigmas[k]) || rows[k].squaredNorm() == 0.0) continue;
    const Eigen::Vector4d h(rows[k][0], rows[k][1], rows[k][2], 0.0);
    const double r = h[0] * (z.x - x_[0]) + h[1] * (z.y - x_[1]) + h[2] * wrap_angle(z.phi - x_[2]);
    const double S = h.dot(P_ * h) + sigmas[k] * sigmas[k];
    const Eigen::Vector4d K = P_ * h / S;
    x_ += K * r;
    x_[2] = wrap_angle(x_[2]);
    P_ = (Eigen::Matrix4d::Identity() - K * h.transpose()) * P_;
  }
}

void Odometry::move_by(double dx, double dy, double sigma_m) {
  if (!std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(sigma_m)) return;
  x_[0] += dx;
  x_[1] += dy;
  P_(0, 0) += sigma_m * sigma_m;
  P_(1, 1) += sigma_m * sigma_m;
}

void Odometry::update(long ticks_left, long ticks_right, double gyro, double dt) {
  if (!(dt > 0) || !std::isfinite(gyro)) return;
  const double per_tick = 2.0 * std::numbers::pi * p_.wheel_radius / p_.encoder_ticks;
  const double d_l = (ticks_left - last_l_) * per_tick, d_r = (ticks_right - last_r_) * per_tick;
  last_l_ = ticks_left, last_r_ = ticks_right;
  const double d = 0.5 * (d_l + d_r);
  predict(d, p_.slip_sigma * std::abs(d) + 0.5 * per_tick, gyro, dt);  // distance noise: slip and quantisation
  // Correct the bias: the encoders' turn rate measures gyro - bias, unbiased but noisy.
  const double omega_enc = (d_r - d_l) / (p_.track * dt);
  const double innovation = omega_enc - (gyro - x_[3]);
  const double r_enc = (std::numbers::sqrt2 * (p_.slip_sigma * std::max(std::abs(d_l), std::abs(d_r)) + per_tick)) / (p_.track * dt);
  const Eigen::Vector4d H(0, 0, 0, -1);
  const double S = H.dot(P_ * H) + r_enc * r_enc;
  // Gated at 3 sigma: wheels skidding through a turn in place (or slipping) turn far more than the
  // body does, and their rate is then no measurement of the gyro's bias.
  if (innovation * innovation > 9.0 * S) return;
  const Eigen::Vector4d K = P_ * H / S;
  x_ += K * innovation;
  P_ = (Eigen::Matrix4d::Identity() - K * H.transpose()) * P_;
}

void mix(double v, double omega, const DriveParams& p, double& v_left, double& v_right) {
  v_left = v - 0.5 * omega * p.track;
  v_right = v + 0.5 * omega * p.track;
  const double peak = std::max(std::abs(v_left), std::abs(v_right));
  if (peak > p.max_wheel_speed) {
    const double k = p.max_wheel_speed / peak;
    v_left *= k, v_right *= k;
  }
}

const char* to_string(Tracker t) { return t == Tracker::mixed_pid ? "mixed-pid" : "kanayama"; }

Tracker tracker_from_string(const std::string& name) {
  if (name == "mixed-pid") return Tracker::mixed_pid;
  if (name == "kanayama") return Tracker::kanayama;
  throw core::InputError(fmt::format("unknown controller '{}' (mixed-pid, kanayama)", name));
}

void TrackingParams::validate() const {
  core::require_positive("tracking.speed", speed);
  core::require_in_range("tracking.rate_hz", rate_hz, 1.0, 1e5);
  core::require_positive("tracking.lookahead", lookahead);
  distance_pid.validate();
  heading_pid.validate();
  core::require_non_negative("tracking.k_x", k_x);
  core::require_non_negative("tracking.k_y", k_y);
  core::require_non_negative("tracking.k_theta", k_theta);
  core::require_positive("tracking.timeout_s", timeout_s);
}

TrackingController::TrackingController(const Path& path, Tracker tracker, const TrackingParams& params, const DriveParams& drive)
    : path_(path), tracker_(tracker), p_(params), drive_(drive), distance_loop_(params.distance_pid), heading_loop_(params.heading_pid) {
  p_.validate();
  drive_.validate();
}

void TrackingController::step(const Pose2& c, double t, double dt, double& v_left, double& v_right) {
  const double s_ref = std::min(p_.speed * t, path_.length());
  const Eigen::Vector2d R = path_.point_at(s_ref), T_r = path_.tangent_at(s_ref);
  const double phi_r = std::atan2(T_r.y(), T_r.x());
  // Eq. 5: the tracking error in the robot's frame.
  const double dx = R.x() - c.x, dy = R.y() - c.y;
  const double e1 = std::cos(c.phi) * dx + std::sin(c.phi) * dy;
  const double e2 = -std::sin(c.phi) * dx + std::cos(c.phi) * dy;
  const double e3 = wrap_angle(phi_r - c.phi);
  double v = 0, omega = 0;
  if (tracker_ == Tracker::mixed_pid) {
    // Loop 1 on the discrete tracking point R(t); loop 2 on the heading to the path point a
    // lookahead ahead of the robot, atan2(y_r - y_c, x_r - x_c); the mixer makes wheel speeds.
    v = p_.speed * std::cos(e3) + distance_loop_.update(0.0, -e1, dt);
    const double s_here = path_.project({c.x, c.y}, hint_);
    const Eigen::Vector2d target = path_.point_at(std::min(s_here + p_.lookahead, path_.length() + p_.lookahead));
    const double heading_error = wrap_angle(std::atan2(target.y() - c.y, target.x() - c.x) - c.phi);
    omega = heading_loop_.update(0.0, -heading_error, dt);
  } else {
    // Kanayama et al.'s law on the error dynamics of Eq. 6, with the path's curvature as omega_r.
    constexpr double ds = 0.005;
    const Eigen::Vector2d ahead = path_.tangent_at(std::min(s_ref + ds, path_.length()));
    const bool moving = s_ref < path_.length();
    const double omega_r = moving ? p_.speed * wrap_angle(std::atan2(ahead.y(), ahead.x()) - phi_r) / ds : 0.0;
    v = (moving ? p_.speed : 0.0) * std::cos(e3) + p_.k_x * e1;
    omega = omega_r + p_.speed * (p_.k_y * e2 + p_.k_theta * std::sin(e3));
  }
  mix(v, omega, drive_, v_left, v_right);
}

bool TrackingController::done(const Pose2& c, double t) const {
  return p_.speed * t >= path_.length() && (Eigen::Vector2d(c.x, c.y) - path_.points().back()).norm() < 0.005;
}

}  // namespace ara::control
