#pragma once
// The magnet-array distance control of the microcontroller: the host's
// control::MagnetArrayController (paper Sec. III-B, both sensors of an array) in integer
// arithmetic for an 8-bit MCU. Gaps in micrometres, commands in PWM counts (+: lifts the array off
// the steel), one update per 1 ms period. Same phases (track the ramped set point with a PI per side
// and a levelling PI, descend-press-confirm for contact, hold), same plausibility checks (out of
// range, stuck, the sides disagreeing, a stalled motor) latched as faults with PWM 0 (the
// self-locking screws hold). The defaults are config/control.yaml's magnet section. Freestanding C++14.
#include <stdint.h>

#include "pid.hpp"
#include "protocol.hpp"

namespace ara {
namespace fw {

/// The numbers of control::MagnetStatus, MagnetFault and MagnetFaultSide.
enum class ArrayStatus : uint8_t { moving = 0, untouched = 1, touched = 2, fault = 3, released = 4 };
enum class ArrayFault : uint8_t { none = 0, sensor_stuck = 1, sensor_out_of_range = 2, sensor_disagree = 3, motor_stalled = 4 };
enum class FaultSide : uint8_t { none = 0, left = 1, right = 2, both = 3 };

struct MagnetArrayParams {
  int32_t period_us = 1000;
  int16_t untouched_gap_um = 1000;
  int16_t released_gap_um = 6000;
  int16_t pwm_limit = 255;
  PiGains side{0.3f, 0.6f, -255, 255};     // per um: config's 300 PWM/mm, 600 PWM/(mm s)
  PiGains level{1.5f, 3.0f, -150, 150};    // per um of left - right
  int16_t rate_feedforward = 18;           // PWM per mm/s of set-point ramp (= per um/ms)
  int16_t lift_um_per_period = 6;          // 6 mm/s
  int16_t lower_um_per_period = 8;         // 8 mm/s
  int16_t filter_alpha_q8 = 77;            // 0.3 in 1/256
  int16_t settle_band_um = 50;
  int16_t settle_samples = 20;
  int16_t contact_zone_um = 50;
  int16_t contact_tolerance_um = 30;
  int16_t contact_confirm_samples = 10;
  int16_t press_pwm = 80;
  int16_t hold_pwm = 20;
  int16_t valid_min_um = -200;
  int16_t valid_max_um = 10000;
  int16_t out_of_range_samples = 3;
  int16_t stuck_samples = 20;
  int16_t disagree_tolerance_um = 300;
  int16_t disagree_samples = 3;
  int16_t disagree_hover_samples = 250;
  int16_t stall_pwm = 180;
  int16_t stall_samples = 20;  // <= kMaxStallSamples
  int16_t stall_motion_um = 60;
};

struct MagnetPwm {
  int16_t left = 0, right = 0;
};

class MagnetArray {
 public:
  static constexpr int kStallAverage = 8;  // a power of two
  static constexpr int kMaxStallSamples = 40;

  explicit MagnetArray(const MagnetArrayParams& p = MagnetArrayParams());
  /// The array is known to be in `mode` at rest: hold it there; clears a fault.
  void reset(WireMode mode);
  /// Go to `mode`; ignored while a fault is latched.
  void set_target(WireMode mode);
  /// Clears a latched fault and holds the array where it is (moving towards the target again).
  void clear_fault();
  /// One period: the commands for these readings (kGapInvalid: out of range).
  MagnetPwm update(int16_t gap_left_um, int16_t gap_right_um);

  WireMode target() const { return target_; }
  ArrayStatus status() const { return status_; }
  ArrayFault fault() const { return fault_; }
  FaultSide fault_side() const { return fault_side_; }
  int16_t setpoint_um() const { return setpoint_; }
  int16_t filtered_um(int side) const { return static_cast<int16_t>(asr(sides_[side].filtered_q8, 8)); }

 private:
  enum class Phase : uint8_t { track, descend, touched, released };
  struct Side {
    Pi pid;
    int32_t filtered_q8 = 0;  // um * 256
    int16_t last_raw = kGapInvalid;
    int16_t last_command = 0;
    int16_t invalid_count = 0;
    int16_t same_count = 0;
    int16_t stall_count = 0;
    bool pressing = false;
    int16_t recent[kStallAverage] = {};
    int32_t recent_sum = 0;
    int16_t history[kMaxStallSamples + 1] = {};  // means of the last kStallAverage readings
    uint8_t recent_at = 0;                       // next slot of recent
    uint8_t history_at = 0;                      // next slot of history
    uint16_t stored = 0;                         // readings stored since reset (saturating)
  };
  /// Starts the ramp from the measured gap towards `mode` (set_target without its checks).
  void go_to(WireMode mode);
  bool plausible(const int16_t raw[2]);
  bool stalled(const int16_t raw[2]);
  MagnetPwm control_law();
  void start_phase(Phase phase);
  void latch(ArrayFault fault, FaultSide side);
  MagnetPwm hold();

  MagnetArrayParams p_;
  Side sides_[2];
  Pi level_;
  Phase phase_ = Phase::track;
  WireMode target_ = WireMode::untouched;
  ArrayStatus status_ = ArrayStatus::moving;
  ArrayFault fault_ = ArrayFault::none;
  FaultSide fault_side_ = FaultSide::none;
  int16_t setpoint_ = 0;
  int16_t ramp_target_ = 0;
  bool have_filter_ = false;
  bool ramp_from_measurement_ = false;
  int16_t disagree_count_ = 0;
  int16_t band_count_ = 0;
  int16_t confirm_count_ = 0;
  int16_t feedforward_per_um_ = 0;  // PWM per um of ramp in one period
};

}  // namespace fw
}  // namespace ara
