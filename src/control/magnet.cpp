#include "ara/control/magnet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::control {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMm = 1.0e3;  // m -> mm

void require_count(std::string_view field, int value, int lo, int hi) {
  core::require_in_range(field, static_cast<double>(value), static_cast<double>(lo), static_cast<double>(hi));
}

void validate_pid(const char* field, const PidGains& g) {
  try {
    g.validate();
  } catch (const core::ParameterError& e) {
    throw core::ParameterError(fmt::format("{}: {}", field, e.what()));
  }
}

}  // namespace

const char* to_string(MagnetMode m) {
  switch (m) {
    case MagnetMode::untouched: return "untouched";
    case MagnetMode::touched: return "touched";
    case MagnetMode::released: return "released";
  }
  return "?";
}

const char* to_string(MagnetStatus s) {
  switch (s) {
    case MagnetStatus::moving: return "moving";
    case MagnetStatus::untouched: return "untouched";
    case MagnetStatus::touched: return "touched";
    case MagnetStatus::fault: return "fault";
    case MagnetStatus::released: return "released";
  }
  return "?";
}

const char* to_string(MagnetFault f) {
  switch (f) {
    case MagnetFault::none: return "none";
    case MagnetFault::sensor_stuck: return "sensor_stuck";
    case MagnetFault::sensor_out_of_range: return "sensor_out_of_range";
    case MagnetFault::sensor_disagree: return "sensor_disagree";
    case MagnetFault::motor_stalled: return "motor_stalled";
  }
  return "?";
}

const char* to_string(MagnetFaultSide s) {
  switch (s) {
    case MagnetFaultSide::none: return "none";
    case MagnetFaultSide::left: return "left";
    case MagnetFaultSide::right: return "right";
    case MagnetFaultSide::both: return "both";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// Controller

void MagnetControlParams::validate() const {
  core::require_positive("magnet_control.period_s", period_s);
  core::require_positive("magnet_control.untouched_gap_m", untouched_gap_m);
  core::require_positive("magnet_control.pwm_limit", pwm_limit);
  validate_pid("magnet_control.side_pid", side_pid);
  validate_pid("magnet_control.level_pid", level_pid);
  core::require_non_negative("magnet_control.rate_feedforward", rate_feedforward);
  core::require_positive("magnet_control.lift_rate_m_per_s", lift_rate_m_per_s);
  core::require_positive("magnet_control.lower_rate_m_per_s", lower_rate_m_per_s);
  core::require_positive("magnet_control.filter_alpha", filter_alpha);
  core::require_in_range("magnet_control.filter_alpha", filter_alpha, 0.0, 1.0);
  core::require_positive("magnet_control.settle_band_m", settle_band_m);
  require_count("magnet_control.settle_samples", settle_samples, 1, 1000000);
  core::require_positive("magnet_control.contact_zone_m", contact_zone_m);
  core::require_positive("magnet_control.contact_tolerance_m", contact_tolerance_m);
  if (contact_tolerance_m > contact_zone_m)
    throw core::ParameterError(fmt::format("magnet_control.contact_tolerance_m ({}) must not exceed magnet_control.contact_zone_m ({})",
                                           contact_tolerance_m, contact_zone_m));
  require_count("magnet_control.contact_confirm_samples", contact_confirm_samples, 1, 1000000);
  core::require_in_range("magnet_control.press_pwm", press_pwm, 0.0, pwm_limit);
  core::require_in_range("magnet_control.hold_pwm", hold_pwm, 0.0, pwm_limit);
  core::require_ordered("magnet_control.valid_min_m", valid_min_m, "magnet_control.valid_max_m", valid_max_m);
  if (released_gap_m <= untouched_gap_m || released_gap_m >= valid_max_m)
    throw core::ParameterError(fmt::format("magnet_control.released_gap_m ({}) must lie between magnet_control.untouched_gap_m ({}) and valid_max_m ({})",
                                           released_gap_m, untouched_gap_m, valid_max_m));
  if (untouched_gap_m >= valid_max_m)
    throw core::ParameterError(fmt::format("magnet_control.untouched_gap_m ({}) must be below magnet_control.valid_max_m ({})",
                                           untouched_gap_m, valid_max_m));
  require_count("magnet_control.out_of_range_samples", out_of_range_samples, 1, 1000000);
  require_count("magnet_control.stuck_samples", stuck_samples, 2, 1000000);
  core::require_positive("magnet_control.disagree_tolerance_m", disagree_tolerance_m);
  require_count("magnet_control.disagree_samples", disagree_samples, 1, 1000000);
  require_count("magnet_control.disagree_hover_samples", disagree_hover_samples, 1, 1000000);
  core::require_positive("magnet_control.stall_pwm", stall_pwm);
  core::require_in_range("magnet_control.stall_pwm", stall_pwm, 0.0, pwm_limit);
  require_count("magnet_control.stall_samples", stall_samples, 1, MagnetArrayController::kMaxStallSamples);
  core::require_positive("magnet_control.stall_motion_m", stall_motion_m);
}

namespace {
const MagnetControlParams& validated(const MagnetControlParams& p) {
  p.validate();
  return p;
}
}  // namespace

MagnetArrayController::MagnetArrayController(const MagnetControlParams& params)
    : p_(validated(params)), level_(p_.level_pid) {
  for (Side& s : sides_) s.pid = Pid(p_.side_pid);
  reset(MagnetMode::untouched);
}

void MagnetArrayController::start_phase(Phase phase) {
  phase_ = phase;
  for (Side& s : sides_) {
    s.pid.reset(0.0);
    s.pressing = false;
    // The stall check judges a phase's motion by its own readings: the running mean and its history
    // restart (a released array's last readings, from before its foot moved, are not this phase's).
    s.stall_count = 0;
    s.recent.fill(0.0);
    s.recent_sum = 0.0;
    s.history.fill(0.0);
    s.stored = 0;
  }
  level_.reset(0.0);
  band_count_ = 0;
  confirm_count_ = 0;
}

void MagnetArrayController::reset(MagnetMode mode) {
  for (Side& s : sides_) {
    s.filtered = 0.0;
    s.last_raw = kNaN;
    s.last_command = 0.0;
    s.invalid_count = 0;
    s.same_count = 0;  // the stall check's state: start_phase
  }
  have_filter_ = false;
  ramp_from_measurement_ = false;
  disagree_count_ = 0;
  fault_ = MagnetFault::none;
  fault_side_ = MagnetFaultSide::none;
  reason_[0] = '\0';
  step_ = 0;
  target_ = mode;
  if (mode == MagnetMode::untouched) {
    setpoint_ = ramp_target_ = p_.untouched_gap_m;
    start_phase(Phase::track);
    status_ = MagnetStatus::moving;
  } else if (mode == MagnetMode::released) {
    setpoint_ = ramp_target_ = p_.released_gap_m;
    start_phase(Phase::released);
    status_ = MagnetStatus::released;
  } else {
    setpoint_ = ramp_target_ = 0.0;
    start_phase(Phase::touched);
    status_ = MagnetStatus::touched;
  }
}

void MagnetArrayController::set_target(MagnetMode mode) {
  if (status_ == MagnetStatus::fault || mode == target_) return;
  target_ = mode;
  ramp_from_measurement_ = true;  // the ramp starts where the array is
  if (mode == MagnetMode::untouched || mode == MagnetMode::released) {
    ramp_target_ = mode == MagnetMode::untouched ? p_.untouched_gap_m : p_.released_gap_m;
    start_phase(Phase::track);
  } else {
    ramp_target_ = -p_.contact_zone_m;  // below the steel, so the last stretch is driven
    start_phase(Phase::descend);
  }
  status_ = MagnetStatus::moving;
}

MagnetCommand MagnetArrayController::hold() {
  for (Side& s : sides_) s.last_command = 0.0;
  return {0.0, 0.0};
}

void MagnetArrayController::latch(MagnetFault fault, MagnetFaultSide side, double value_m) {
  status_ = MagnetStatus::fault;
  fault_ = fault;
  fault_side_ = side;
  const char* name = to_string(side);
  const double mm = value_m * kMm;
  switch (fault) {
    case MagnetFault::sensor_stuck:
      std::snprintf(reason_.data(), reason_.size(), "%s distance sensor stuck: reading %.3f mm unchanged for %d samples",
                    name, mm, p_.stuck_samples);
      break;
    case MagnetFault::sensor_out_of_range:
      std::snprintf(reason_.data(), reason_.size(),
                    "%s distance sensor out of range: reading %.3f mm outside [%.2f, %.2f] mm for %d samples", name, mm,
                    p_.valid_min_m * kMm, p_.valid_max_m * kMm, p_.out_of_range_samples);
      break;
    case MagnetFault::sensor_disagree:
      std::snprintf(reason_.data(), reason_.size(),
                    "distance sensors disagree: left - right = %.3f mm, beyond %.2f mm for %d samples", mm,
                    p_.disagree_tolerance_m * kMm, disagree_count_);
      break;
    case MagnetFault::motor_stalled:
      std::snprintf(reason_.data(), reason_.size(),
                    "%s motor stalled: |command| >= %.0f PWM for %d samples moved the gap only %.3f mm", name,
                    p_.stall_pwm, p_.stall_samples, mm);
      break;
    case MagnetFault::none:
      reason_[0] = '\0';
      break;
  }
}

MagnetCommand MagnetArrayController::update(const MagnetMeasurement& m) {
  ++step_;
  if (status_ == MagnetStatus::fault || phase_ == Phase::released) return hold();  // released: self-locking screws hold it
  const double raw[2] = {m.gap_left_m, m.gap_right_m};
  if (!plausible(raw) || stalled(raw)) return hold();
  return control_law();
}

bool MagnetArrayController::plausible(const double raw[2]) {
  const MagnetFaultSide which[2] = {MagnetFaultSide::left, MagnetFaultSide::right};
  // Out of range: hold at once (never drive on an unknown gap), a fault once it persists.
  bool valid = true;
  for (int i = 0; i < 2; ++i) {
    Side& s = sides_[i];
    if (std::isfinite(raw[i]) && raw[i] >= p_.valid_min_m && raw[i] <= p_.valid_max_m) {
      s.invalid_count = 0;
      continue;
    }
    valid = false;
    if (target_ == MagnetMode::released) continue;  // lifting off: the steel may already be out of reach
    if (++s.invalid_count >= p_.out_of_range_samples) {
      latch(MagnetFault::sensor_out_of_range, which[i], raw[i]);
      return false;
    }
  }
  if (!valid) return false;

  // Stuck: a live sensor's noise changes its reading (noise above the resolution), a stuck one repeats it.
  for (int i = 0; i < 2; ++i) {
    Side& s = sides_[i];
    s.same_count = raw[i] == s.last_raw ? s.same_count + 1 : 0;
    s.last_raw = raw[i];
    if (s.same_count + 1 >= p_.stuck_samples) {
      latch(MagnetFault::sensor_stuck, which[i], raw[i]);
      return false;
    }
  }

  for (int i = 0; i < 2; ++i) {
    Side& s = sides_[i];
    s.filtered = have_filter_ ? s.filtered + p_.filter_alpha * (raw[i] - s.filtered) : raw[i];
  }
  have_filter_ = true;

  // Disagreement. Hovering (the track phase), the foot rocks on its wheels when it turns and stops,
  // faster than the screws follow: the levelling keeps acting, and only a disagreement it does not
  // remove within disagree_hover_samples is a fault (a sudden bias of a sensor makes the levelling
  // drive hard without moving the readings, which the stall check finds; the touch-down's strict
  // rule is the next check). Descending, pressing or touched, a level array on steel cannot produce
  // one: hold while it lasts, a fault once it persists.
  const double difference = raw[0] - raw[1];
  if (std::abs(difference) > p_.disagree_tolerance_m) {
    const bool hovering = phase_ == Phase::track;
    if (++disagree_count_ >= (hovering ? p_.disagree_hover_samples : p_.disagree_samples)) {
      latch(MagnetFault::sensor_disagree, MagnetFaultSide::both, difference);
      return false;
    }
    return hovering;
  }
  disagree_count_ = 0;
  return true;
}

bool MagnetArrayController::stalled(const double raw[2]) {
  const MagnetFaultSide which[2] = {MagnetFaultSide::left, MagnetFaultSide::right};
  // Stall: a large command over the last stall_samples periods that did not move the gap (the mean
  // of the last readings, less noisy than one). Pressing into the steel stalls the screw on purpose,
  // so contact is left out.
  const int ring = kMaxStallSamples + 1;
  for (int i = 0; i < 2; ++i) {
    Side& s = sides_[i];
    const int slot = static_cast<int>(s.stored % kStallAverage);
    s.recent_sum += raw[i] - s.recent[slot];
    s.recent[slot] = raw[i];
    const int count = static_cast<int>(std::min<long>(s.stored + 1, kStallAverage));
    const double mean = s.recent_sum / count;
    const bool into_contact = s.last_command < 0 && s.filtered <= p_.contact_zone_m;
    const bool eligible = phase_ != Phase::touched && !s.pressing && !into_contact;
    s.stall_count = eligible && std::abs(s.last_command) >= p_.stall_pwm ? s.stall_count + 1 : 0;
    if (s.stall_count >= p_.stall_samples && s.stored >= p_.stall_samples + kStallAverage) {
      const double moved = mean - s.history[(s.stored - p_.stall_samples) % ring];
      if (std::abs(moved) < p_.stall_motion_m) {
        latch(MagnetFault::motor_stalled, which[i], moved);
        return true;
      }
    }
    s.history[s.stored % ring] = mean;
    ++s.stored;
  }
  return false;
}

MagnetCommand MagnetArrayController::control_law() {
  if (ramp_from_measurement_) {
    setpoint_ = 0.5 * (sides_[0].filtered + sides_[1].filtered);
    ramp_from_measurement_ = false;
  }
  const double dt = p_.period_s;
  const double f0 = sides_[0].filtered;
  const double f1 = sides_[1].filtered;
  double u[2] = {0.0, 0.0};
  double feedforward = 0.0;  // PWM, for the set point's rate
  if (phase_ != Phase::touched) {
    const double before = setpoint_;
    const double rate = ramp_target_ > setpoint_ ? p_.lift_rate_m_per_s : p_.lower_rate_m_per_s;
    setpoint_ = ramp_target_ > setpoint_ ? std::min(ramp_target_, setpoint_ + rate * dt)
                                         : std::max(ramp_target_, setpoint_ - rate * dt);
    feedforward = p_.rate_feedforward * (setpoint_ - before) / dt * kMm;
  }
  switch (phase_) {
    case Phase::track: {
      const double level = level_.update(0.0, (f0 - f1) * kMm, dt);
      u[0] = sides_[0].pid.update(setpoint_ * kMm, f0 * kMm, dt) + feedforward + level;
      u[1] = sides_[1].pid.update(setpoint_ * kMm, f1 * kMm, dt) + feedforward - level;
      const bool in_band = setpoint_ == ramp_target_ && std::abs(f0 - ramp_target_) <= p_.settle_band_m &&
                           std::abs(f1 - ramp_target_) <= p_.settle_band_m;
      band_count_ = in_band ? band_count_ + 1 : 0;
      status_ = band_count_ >= p_.settle_samples ? MagnetStatus::untouched : MagnetStatus::moving;
      if (status_ == MagnetStatus::untouched && target_ == MagnetMode::released) {
        start_phase(Phase::released);
        status_ = MagnetStatus::released;
      }
      break;
    }
    case Phase::descend: {
      for (Side& s : sides_)
        if (s.filtered <= p_.contact_zone_m) s.pressing = true;
      const bool any_pressing = sides_[0].pressing || sides_[1].pressing;
      // The levelling term only while neither side touches: it would lift a side off the steel.
      const double level = any_pressing ? 0.0 : level_.update(0.0, (f0 - f1) * kMm, dt);
      const double f[2] = {f0, f1};
      for (int i = 0; i < 2; ++i) {
        Side& s = sides_[i];
        u[i] = s.pressing ? -p_.press_pwm
                          : s.pid.update(setpoint_ * kMm, f[i] * kMm, dt) + feedforward + (i == 0 ? level : -level);
      }
      const bool contact = sides_[0].pressing && sides_[1].pressing && f0 <= p_.contact_tolerance_m &&
                           f1 <= p_.contact_tolerance_m;
      confirm_count_ = contact ? confirm_count_ + 1 : 0;
      status_ = MagnetStatus::moving;
      if (confirm_count_ >= p_.contact_confirm_samples) {
        start_phase(Phase::touched);
        setpoint_ = ramp_target_ = 0.0;
        status_ = MagnetStatus::touched;
        u[0] = u[1] = -p_.hold_pwm;
      }
      break;
    }
    case Phase::touched:
      u[0] = u[1] = -p_.hold_pwm;
      status_ = MagnetStatus::touched;
      break;
    case Phase::released:
      break;
  }
  for (int i = 0; i < 2; ++i) {
    u[i] = std::clamp(u[i], -p_.pwm_limit, p_.pwm_limit);
    sides_[i].last_command = u[i];
  }
  return {u[0], u[1]};
}

}  // namespace ara::control
