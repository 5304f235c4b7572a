#include "magnet_array.hpp"

namespace ara {
namespace fw {

namespace {
int16_t abs16(int32_t v) { return static_cast<int16_t>(v < 0 ? -v : v); }
int16_t clamp16(int32_t v, int16_t limit) {
  return static_cast<int16_t>(v > limit ? limit : (v < -limit ? -limit : v));
}
}  // namespace

MagnetArray::MagnetArray(const MagnetArrayParams& p)
    : p_(p), level_(p.level, p.period_us), feedforward_per_um_(static_cast<int16_t>(p.rate_feedforward * 1000L / p.period_us)) {
  for (Side& s : sides_) s.pid = Pi(p_.side, p_.period_us);
  if (p_.stall_samples > kMaxStallSamples) p_.stall_samples = kMaxStallSamples;
  reset(WireMode::untouched);
}

void MagnetArray::start_phase(Phase phase) {
  phase_ = phase;
  for (Side& s : sides_) {
    s.pid.reset();
    s.pressing = false;
    // The stall check judges a phase's motion by its own readings: the running mean and its history
    // restart (a released array's last readings, from before its foot moved, are not this phase's).
    s.stall_count = 0;
    for (int16_t& r : s.recent) r = 0;
    s.recent_sum = 0;
    for (int16_t& h : s.history) h = 0;
    s.recent_at = 0;
    s.history_at = 0;
    s.stored = 0;
  }
  level_.reset();
  band_count_ = 0;
  confirm_count_ = 0;
}

void MagnetArray::reset(WireMode mode) {
  for (Side& s : sides_) {
    s.filtered_q8 = 0;
    s.last_raw = kGapInvalid;
    s.last_command = 0;
    s.invalid_count = 0;
    s.same_count = 0;  // the stall check's state: start_phase
  }
  have_filter_ = false;
  ramp_from_measurement_ = false;
  disagree_count_ = 0;
  fault_ = ArrayFault::none;
  fault_side_ = FaultSide::none;
  target_ = mode;
  if (mode == WireMode::untouched) {
    setpoint_ = ramp_target_ = p_.untouched_gap_um;
    start_phase(Phase::track);
    status_ = ArrayStatus::moving;
  } else if (mode == WireMode::released) {
    setpoint_ = ramp_target_ = p_.released_gap_um;
    start_phase(Phase::released);
    status_ = ArrayStatus::released;
  } else {
    setpoint_ = ramp_target_ = 0;
    start_phase(Phase::touched);
    status_ = ArrayStatus::touched;
  }
}

void MagnetArray::set_target(WireMode mode) {
  if (status_ == ArrayStatus::fault || mode == target_) return;
  go_to(mode);
}

void MagnetArray::go_to(WireMode mode) {
  target_ = mode;
  ramp_from_measurement_ = true;
  if (mode == WireMode::touched) {
    ramp_target_ = static_cast<int16_t>(-p_.contact_zone_um);  // below the steel: the last stretch is driven
    start_phase(Phase::descend);
  } else {
    ramp_target_ = mode == WireMode::untouched ? p_.untouched_gap_um : p_.released_gap_um;
    start_phase(Phase::track);
  }
  status_ = ArrayStatus::moving;
}

void MagnetArray::clear_fault() {
  if (status_ != ArrayStatus::fault) return;
  fault_ = ArrayFault::none;
  fault_side_ = FaultSide::none;
  status_ = ArrayStatus::moving;
  for (Side& s : sides_) {
    s.invalid_count = 0;
    s.same_count = 0;
    s.stall_count = 0;
  }
  disagree_count_ = 0;
  go_to(target_);  // from where it is held
}

MagnetPwm MagnetArray::hold() {
  for (Side& s : sides_) s.last_command = 0;
  return MagnetPwm();
}

void MagnetArray::latch(ArrayFault fault, FaultSide side) {
  status_ = ArrayStatus::fault;
  fault_ = fault;
  fault_side_ = side;
}

MagnetPwm MagnetArray::update(int16_t gap_left_um, int16_t gap_right_um) {
  if (status_ == ArrayStatus::fault || phase_ == Phase::released) return hold();
  const int16_t raw[2] = {gap_left_um, gap_right_um};
  if (!plausible(raw) || stalled(raw)) return hold();
  return control_law();
}

bool MagnetArray::plausible(const int16_t raw[2]) {
  const FaultSide which[2] = {FaultSide::left, FaultSide::right};
  bool valid = true;
  for (int i = 0; i < 2; ++i) {
    Side& s = sides_[i];
    if (raw[i] != kGapInvalid && raw[i] >= p_.valid_min_um && raw[i] <= p_.valid_max_um) {
      s.invalid_count = 0;
      continue;
    }
    valid = false;
    if (target_ == WireMode::released) continue;  // lifting off: the steel may already be out of reach
    if (++s.invalid_count >= p_.out_of_range_samples) {
      latch(ArrayFault::sensor_out_of_range, which[i]);
      return false;
    }
  }
  if (!valid) return false;
  for (int i = 0; i < 2; ++i) {
    Side& s = sides_[i];
    s.same_count = raw[i] == s.last_raw ? static_cast<int16_t>(s.same_count + 1) : 0;
    s.last_raw = raw[i];
    if (s.same_count + 1 >= p_.stuck_samples) {
      latch(ArrayFault::sensor_stuck, which[i]);
      return false;
    }
  }
  for (int i = 0; i < 2; ++i) {
    Side& s = sides_[i];
    const int32_t raw_q8 = static_cast<int32_t>(raw[i]) * 256;
    s.filtered_q8 = have_filter_ ? s.filtered_q8 + asr(p_.filter_alpha_q8 * (raw_q8 - s.filtered_q8), 8) : raw_q8;
  }
  have_filter_ = true;
  // Hovering (track), the levelling keeps acting: a foot rocking on its wheels is not a fault unless
  // the disagreement outlasts disagree_hover_samples; on steel, the motors hold while it lasts.
  if (abs16(static_cast<int32_t>(raw[0]) - raw[1]) > p_.disagree_tolerance_um) {
    const bool hovering = phase_ == Phase::track;
    if (++disagree_count_ >= (hovering ? p_.disagree_hover_samples : p_.disagree_samples)) {
      latch(ArrayFault::sensor_disagree, FaultSide::both);
      return false;
    }
    return hovering;
  }
  disagree_count_ = 0;
  return true;
}

bool MagnetArray::stalled(const int16_t raw[2]) {
  const FaultSide which[2] = {FaultSide::left, FaultSide::right};
  const int ring = kMaxStallSamples + 1;
  for (int i = 0; i < 2; ++i) {
    Side& s = sides_[i];
    s.recent_sum += raw[i] - s.recent[s.recent_at];
    s.recent[s.recent_at] = raw[i];
    s.recent_at = static_cast<uint8_t>((s.recent_at + 1) & (kStallAverage - 1));
    const int count = s.stored + 1 < kStallAverage ? s.stored + 1 : kStallAverage;
    const int16_t mean = static_cast<int16_t>(count == kStallAverage ? asr(s.recent_sum, 3) : s.recent_sum / count);
    const bool into_contact = s.last_command < 0 && s.filtered_q8 <= static_cast<int32_t>(p_.contact_zone_um) * 256;
    const bool eligible = phase_ != Phase::touched && !s.pressing && !into_contact;
    s.stall_count = eligible && abs16(s.last_command) >= p_.stall_pwm ? static_cast<int16_t>(s.stall_count + 1) : 0;
    if (s.stall_count >= p_.stall_samples && s.stored >= static_cast<uint16_t>(p_.stall_samples + kStallAverage)) {
      const int back = s.history_at - p_.stall_samples;
      const int32_t moved = static_cast<int32_t>(mean) - s.history[back < 0 ? back + ring : back];
      if (abs16(moved) < p_.stall_motion_um) {
        latch(ArrayFault::motor_stalled, which[i]);
        return true;
      }
    }
    s.history[s.history_at] = mean;
    s.history_at = static_cast<uint8_t>(s.history_at + 1 == ring ? 0 : s.history_at + 1);
    if (s.stored < 0xFFFF) ++s.stored;
  }
  return false;
}

MagnetPwm MagnetArray::control_law() {
  const int16_t f0 = filtered_um(0);
  const int16_t f1 = filtered_um(1);
  if (ramp_from_measurement_) {
    setpoint_ = static_cast<int16_t>(asr(static_cast<int32_t>(f0) + f1, 1));
    ramp_from_measurement_ = false;
  }
  int32_t u[2] = {0, 0};
  int32_t feedforward = 0;
  if (phase_ != Phase::touched) {
    const int16_t before = setpoint_;
    if (ramp_target_ > setpoint_) {
      const int32_t next = static_cast<int32_t>(setpoint_) + p_.lift_um_per_period;
      setpoint_ = static_cast<int16_t>(next < ramp_target_ ? next : ramp_target_);
    } else {
      const int32_t next = static_cast<int32_t>(setpoint_) - p_.lower_um_per_period;
      setpoint_ = static_cast<int16_t>(next > ramp_target_ ? next : ramp_target_);
    }
    feedforward = static_cast<int32_t>(feedforward_per_um_) * (setpoint_ - before);
  }
  switch (phase_) {
    case Phase::track: {
      const int32_t level = level_.update(-(static_cast<int32_t>(f0) - f1));
      u[0] = sides_[0].pid.update(static_cast<int32_t>(setpoint_) - f0) + feedforward + level;
      u[1] = sides_[1].pid.update(static_cast<int32_t>(setpoint_) - f1) + feedforward - level;
      const bool in_band = setpoint_ == ramp_target_ && abs16(static_cast<int32_t>(f0) - ramp_target_) <= p_.settle_band_um &&
                           abs16(static_cast<int32_t>(f1) - ramp_target_) <= p_.settle_band_um;
      band_count_ = in_band ? static_cast<int16_t>(band_count_ + 1) : 0;
      status_ = band_count_ >= p_.settle_samples ? ArrayStatus::untouched : ArrayStatus::moving;
      if (status_ == ArrayStatus::untouched && target_ == WireMode::released) {
        start_phase(Phase::released);
        status_ = ArrayStatus::released;
      }
      break;
    }
    case Phase::descend: {
      for (Side& s : sides_)
        if (s.filtered_q8 <= static_cast<int32_t>(p_.contact_zone_um) * 256) s.pressing = true;
      const bool any_pressing = sides_[0].pressing || sides_[1].pressing;
      const int32_t level = any_pressing ? 0 : level_.update(-(static_cast<int32_t>(f0) - f1));
      const int16_t f[2] = {f0, f1};
      for (int i = 0; i < 2; ++i) {
        Side& s = sides_[i];
        u[i] = s.pressing ? -p_.press_pwm
                          : s.pid.update(static_cast<int32_t>(setpoint_) - f[i]) + feedforward + (i == 0 ? level : -level);
      }
      const bool contact = sides_[0].pressing && sides_[1].pressing && f0 <= p_.contact_tolerance_um &&
                           f1 <= p_.contact_tolerance_um;
      confirm_count_ = contact ? static_cast<int16_t>(confirm_count_ + 1) : 0;
      status_ = ArrayStatus::moving;
      if (confirm_count_ >= p_.contact_confirm_samples) {
        start_phase(Phase::touched);
        setpoint_ = ramp_target_ = 0;
        status_ = ArrayStatus::touched;
        u[0] = u[1] = -p_.hold_pwm;
      }
      break;
    }
    case Phase::touched:
      u[0] = u[1] = -p_.hold_pwm;
      status_ = ArrayStatus::touched;
      break;
    case Phase::released:
      break;
  }
  MagnetPwm out;
  out.left = clamp16(u[0], p_.pwm_limit);
  out.right = clamp16(u[1], p_.pwm_limit);
  sides_[0].last_command = out.left;
  sides_[1].last_command = out.right;
  return out;
}

}  // namespace fw
}  // namespace ara
