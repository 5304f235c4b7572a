#include "ara/control/pid.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::control {

void PidGains::validate() const {
  core::require_non_negative("pid.kp", kp);
  core::require_non_negative("pid.ki", ki);
  core::require_non_negative("pid.kd", kd);
  core::require_non_negative("pid.derivative_tau", derivative_tau);
  core::require_in_range("pid.setpoint_weight", setpoint_weight, 0.0, 1.0);
  if (std::isnan(output_min) || std::isnan(output_max) || !(output_min < output_max))
    throw core::ParameterError(fmt::format("pid.output_min ({}) must be less than pid.output_max ({})", output_min, output_max));
}

Pid::Pid(const PidGains& gains) : gains_(gains) { gains_.validate(); }

double Pid::update(double r, double y, double dt) {
  if (!(dt > 0) || !std::isfinite(r) || !std::isfinite(y) || !std::isfinite(dt)) {
    ++rejected_;
    return output_;
  }
  if (!have_measurement_) {
    last_measurement_ = y;
    have_measurement_ = true;
  }
  // Derivative on the measurement, low-pass filtered.
  const double raw = -(y - last_measurement_) / dt;
  const double alpha = gains_.derivative_tau > 0 ? dt / (gains_.derivative_tau + dt) : 1.0;
  derivative_ += alpha * (raw - derivative_);
  last_measurement_ = y;
  last_weighted_error_ = gains_.setpoint_weight * r - y;
  const double p = gains_.kp * last_weighted_error_;
  const double d = gains_.kd * derivative_;
  if (!automatic_) return output_;
  integral_ += gains_.ki * (r - y) * dt;
  // Anti-windup: the integral only holds what the limits leave room for.
  integral_ = std::clamp(integral_, std::min(0.0, gains_.output_min - p - d), std::max(0.0, gains_.output_max - p - d));
  output_ = std::clamp(p + integral_ + d, gains_.output_min, gains_.output_max);
  return output_;
}

void Pid::set_manual(double output) {
  automatic_ = false;
  if (std::isfinite(output)) output_ = std::clamp(output, gains_.output_min, gains_.output_max);
}

void Pid::set_automatic() {
  if (automatic_) return;
  automatic_ = true;
  integral_ = output_ - gains_.kp * last_weighted_error_ - gains_.kd * derivative_;  // bumpless: the next output starts here
}

void Pid::set_gains(const PidGains& gains) {
  gains.validate();
  gains_ = gains;
  // Keep the output continuous: the integral takes up what the new P and D would change.
  if (automatic_ && have_measurement_) integral_ = output_ - gains_.kp * last_weighted_error_ - gains_.kd * derivative_;
  output_ = std::clamp(output_, gains_.output_min, gains_.output_max);
}

void Pid::reset(double output) {
  derivative_ = 0.0;
  have_measurement_ = false;
  last_weighted_error_ = 0.0;
  output_ = std::isfinite(output) ? std::clamp(output, gains_.output_min, gains_.output_max) : 0.0;
  integral_ = output_;
}

}  // namespace ara::control
