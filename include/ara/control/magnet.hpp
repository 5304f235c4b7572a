#pragma once
// Magnet-array distance control (paper section III-B): the two-sensor controller of one magnet
// array (a bar lifted by two DC motors on lead screws, one gap sensor at each side) for the
// untouched (1 mm) and touched (0 mm) modes with fault detection. Gaps are in metres (SI). The
// plant model and the simulation runner are in ara/sim/magnet_plant.hpp.
#include <array>

#include "ara/control/pid.hpp"
#include "ara/core/params.hpp"

namespace ara::control {

enum class MagnetSide : int { left = 0, right = 1 };
/// untouched: the 1 mm gap of the mobile mode; touched: 0 mm, pressed on the steel; released: lifted
/// to released_gap_m and held there with the readings ignored (a swinging foot sees no steel).
enum class MagnetMode { untouched, touched, released };
/// Controller status: moving (on the way or out of the band), untouched (settled at the gap set
/// point), touched (contact confirmed and held), fault (holding, see fault()), released (lifted
/// and held).
enum class MagnetStatus : int { moving = 0, untouched = 1, touched = 2, fault = 3, released = 4 };
enum class MagnetFault { none, sensor_stuck, sensor_out_of_range, sensor_disagree, motor_stalled };
/// Which side a fault was found on; a disagreement between the sensors is `both`.
enum class MagnetFaultSide { none, left, right, both };

const char* to_string(MagnetMode m);
const char* to_string(MagnetStatus s);
const char* to_string(MagnetFault f);
const char* to_string(MagnetFaultSide s);

/// One reading of both distance sensors (m); NaN where a sensor is out of range.
struct MagnetMeasurement {
  double gap_left_m = 0.0;
  double gap_right_m = 0.0;
};

/// Motor commands in PWM counts, positive lifts the array away from the steel.
struct MagnetCommand {
  double pwm_left = 0.0;
  double pwm_right = 0.0;
};

/// The controller's choices. Both PIDs work on gaps in millimetres and output PWM counts.
struct MagnetControlParams {
  double period_s = 1.0e-3;
  double untouched_gap_m = 1.0e-3;
  double released_gap_m = 6.0e-3;  // m, where a released array is lifted to: config/robot.yaml magnets (not in visit())
  double pwm_limit = 255.0;
  PidGains side_pid{/*kp*/ 300.0, /*ki*/ 600.0, /*kd*/ 0.0, /*output_min*/ -255.0, /*output_max*/ 255.0};
  PidGains level_pid{/*kp*/ 1500.0, /*ki*/ 3000.0, /*kd*/ 0.0, /*output_min*/ -150.0, /*output_max*/ 150.0};
  double rate_feedforward = 18.0;
  double lift_rate_m_per_s = 6.0e-3;
  double lower_rate_m_per_s = 8.0e-3;
  double filter_alpha = 0.3;
  double settle_band_m = 0.05e-3;
  int settle_samples = 20;
  double contact_zone_m = 0.05e-3;
  double contact_tolerance_m = 0.03e-3;
  int contact_confirm_samples = 10;
  double press_pwm = 80.0;
  double hold_pwm = 20.0;
  double valid_min_m = -0.2e-3;
  double valid_max_m = 10.0e-3;
  int out_of_range_samples = 3;
  int stuck_samples = 20;
  double disagree_tolerance_m = 0.3e-3;
  int disagree_samples = 3;
  int disagree_hover_samples = 250;
  double stall_pwm = 180.0;
  int stall_samples = 20;
  double stall_motion_m = 0.06e-3;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, period_s, "s", "update() is called at this rate");
    ARA_PARAM(v, untouched_gap_m, "m", "the untouched-mode gap");
    ARA_PARAM(v, pwm_limit, "PWM counts", "limit of each side's command");
    ARA_PARAM(v, side_pid, "", "One per side on its own gap: kp PWM/mm, ki PWM/(mm s). (The public firmware: 40, 10, 0, one sensor.)");
    ARA_PARAM(v, level_pid, "", "Levelling, on g_left - g_right (mm, set point 0): its output is added left and subtracted right. Stiffer than the per-side loops: the tilt must stay within 0.1 mm, the heave rides on the feedforward.");
    ARA_PARAM(v, rate_feedforward, "PWM s/mm", "PWM per mm/s of set-point ramp, added to both sides (no-load: 20)");
    ARA_PARAM(v, lift_rate_m_per_s, "m/s", "set-point ramp away from the steel");
    ARA_PARAM(v, lower_rate_m_per_s, "m/s", "set-point ramp towards the steel");
    ARA_PARAM(v, filter_alpha, "", "weight of a new reading in the gap filter (1: none)");
    ARA_PARAM(v, settle_band_m, "m", "untouched once both filtered gaps are this close to the set point");
    ARA_PARAM(v, settle_samples, "", "samples in the band before reporting untouched");
    ARA_PARAM(v, contact_zone_m, "m", "a side whose filtered gap is below this presses into contact");
    ARA_PARAM(v, contact_tolerance_m, "m", "both filtered gaps below this ...");
    ARA_PARAM(v, contact_confirm_samples, "", "... for this many samples, while pressing: touched");
    ARA_PARAM(v, press_pwm, "PWM counts", "downward drive of a side in the contact zone");
    ARA_PARAM(v, hold_pwm, "PWM counts", "downward command holding contact");
    ARA_PARAM(v, valid_min_m, "m", "readings below this (or NaN) are out of range");
    ARA_PARAM(v, valid_max_m, "m", "readings above this are out of range");
    ARA_PARAM(v, out_of_range_samples, "", "consecutive invalid readings: sensor_out_of_range");
    ARA_PARAM(v, stuck_samples, "", "identical readings in a row: sensor_stuck (the noise makes a live sensor change)");
    ARA_PARAM(v, disagree_tolerance_m, "m", "|left - right| beyond this ...");
    ARA_PARAM(v, disagree_samples, "", "... this many samples in a row: sensor_disagree (descending, pressing, touched: the motors held meanwhile)");
    ARA_PARAM(v, disagree_hover_samples, "", "... or, hovering (the untouched gap, or lifting or lowering to it), this many while the levelling acts: the foot rocks on its wheels as it turns, and a disagreement the levelling removes is that, not a fault");
    ARA_PARAM(v, stall_pwm, "PWM counts", "a command at least this large ...");
    ARA_PARAM(v, stall_samples, "", "... for this many samples (<= 100) ...");
    ARA_PARAM(v, stall_motion_m, "m", "... that moved the gap (mean of 8 readings) less than this: motor_stalled");
  }

  /// Throws ParameterError naming the field and its value.
  void validate() const;
};

/// Two-sensor distance control of one array: a PID per side on its own gap following a ramped set
/// point, a levelling PID on the difference, the touch sequence (descend, press, confirm, hold),
/// and fault detection. A reading that is invalid or disagrees gets PWM 0 at once; a fault (latched
/// until reset()) gets PWM 0 on both motors: the self-locking screws hold the array where it is
/// (a back-drivable screw would creep towards the steel, about 0.15 mm/s at 1 mm with the defaults).
/// update() neither allocates nor throws.
class MagnetArrayController {
 public:
  explicit MagnetArrayController(const MagnetControlParams& params = {});  // validates
  /// The array is known to be in `mode` (at rest): hold it there. Clears any fault.
  void reset(MagnetMode mode);
  /// Go to `mode`; ignored while a fault is latched.
  void set_target(MagnetMode mode);
  /// One control period: the motor commands for these readings.
  MagnetCommand update(const MagnetMeasurement& m);

  MagnetMode target() const { return target_; }
  MagnetStatus status() const { return status_; }
  MagnetFault fault() const { return fault_; }
  MagnetFaultSide fault_side() const { return fault_side_; }
  /// A sentence for people: what was detected, with the values (empty without a fault).
  const char* reason() const { return reason_.data(); }
  double setpoint_m() const { return setpoint_; }
  double filtered_gap_m(MagnetSide s) const { return sides_[static_cast<int>(s)].filtered; }
  const MagnetControlParams& params() const { return p_; }

  static constexpr int kMaxStallSamples = 100;

 private:
  enum class Phase { track, descend, touched, released };
  static constexpr int kStallAverage = 8;  // readings averaged for the stall check's gap
  struct Side {
    Pid pid;
    double filtered = 0.0;     // m
    double last_raw = 0.0;     // m
    double last_command = 0.0; // PWM applied over the last period
    int invalid_count = 0;
    int same_count = 0;
    int stall_count = 0;
    bool pressing = false;
    std::array<double, kStallAverage> recent{};             // last readings, a ring
    double recent_sum = 0.0;
    std::array<double, kMaxStallSamples + 1> history{};     // their averages, a ring
    long stored = 0;                                        // readings stored since reset
  };
  // The three parts of update(): the readings' plausibility (out of range, stuck, disagreeing; false:
  // hold this period, a fault latched once it persists) with the gap filter; the stall check (true: a
  // motor stalled, latched); the set point's ramp and the phase's control law.
  bool plausible(const double raw[2]);
  bool stalled(const double raw[2]);
  MagnetCommand control_law();
  void start_phase(Phase phase);
  void latch(MagnetFault fault, MagnetFaultSide side, double value_m);
  MagnetCommand hold();

  MagnetControlParams p_;
  std::array<Side, 2> sides_;
  Pid level_;
  Phase phase_ = Phase::track;
  MagnetMode target_ = MagnetMode::untouched;
  MagnetStatus status_ = MagnetStatus::moving;
  MagnetFault fault_ = MagnetFault::none;
  MagnetFaultSide fault_side_ = MagnetFaultSide::none;
  std::array<char, 160> reason_{};
  double setpoint_ = 0.0;      // m
  double ramp_target_ = 0.0;   // m
  bool have_filter_ = false;
  bool ramp_from_measurement_ = false;
  int disagree_count_ = 0;
  int band_count_ = 0;
  int confirm_count_ = 0;
  long step_ = 0;
};

}  // namespace ara::control
