#pragma once
// Magnet-array distance control (paper section III-B): a plant model of one magnet array (a bar
// lifted by two DC motors on lead screws, one gap sensor at each side), the two-sensor controller
// for the untouched (1 mm) and touched (0 mm) modes with fault detection, and a simulation runner.
// Gaps are in metres (SI); the run summaries' *_mm fields are in millimetres, as named.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "ara/control/pid.hpp"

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
/// Faults the plant's distance sensors can be given.
enum class MagnetSensorFault { none, stuck, out_of_range, bias };

const char* to_string(MagnetMode m);
const char* to_string(MagnetStatus s);
const char* to_string(MagnetFault f);
const char* to_string(MagnetFaultSide s);

/// Our choices for one magnet array (the paper gives none). Magnetic attraction of one half:
///   F(g) = magnet_force_contact_n / (1 + g / magnet_gap_scale_m)^2    (200 N at 0, 50 N at 1 mm).
/// Each end of the rigid bar is one degree of freedom (heave and tilt), carrying half the mass and
/// half the magnets. Motor: u PWM -> V = u / pwm_max * supply, i = (V - Ke w) / R, torque Kt i,
/// through the gearbox and screw to F = Kt i * gear * 2 pi / lead. Thread friction grows with the
/// axial (magnetic) load: F_f = coulomb + (1/efficiency - 1) |F_mag|, so lifting F takes F / efficiency
/// and, with efficiency < 0.5, the magnets cannot back-drive the screw (self-locking: PWM 0 holds).
struct MagnetPlantParams {
  double magnet_force_contact_n = 200.0;     // N, attraction of one array half at contact (F0)
  double magnet_gap_scale_m = 1.0e-3;        // m, g0 in F(g)
  double moving_mass_kg = 1.2;               // kg, the whole array (bar and magnets)
  double supply_voltage_v = 12.0;            // V, at |PWM| = pwm_max
  double pwm_max = 255.0;                    // PWM counts for the full supply voltage
  double armature_resistance_ohm = 4.0;      // ohm, per motor
  double motor_constant = 0.01;              // N m/A = V s/rad (Kt = Ke), per motor
  double rotor_inertia_kgm2 = 5.0e-8;        // kg m^2, rotor and gearbox input, at the motor shaft
  double gear_ratio = 30.0;                  // motor turns per screw turn
  double screw_lead_m = 2.0e-3;              // m of travel per screw turn
  double screw_efficiency = 0.4;             // forward efficiency of the screw thread, (0, 1]
  double coulomb_friction_n = 10.0;          // N per side, load-independent part
  double viscous_friction_n_s_per_m = 500.0; // N s/m per side
  std::array<double, 2> motor_constant_scale{1.0, 1.0};  // per side (left, right): multiplies Kt = Ke
  std::array<double, 2> friction_scale{1.0, 1.0};        // per side: multiplies both friction terms
  double step_s = 1.0e-4;                    // s, internal integration step (semi-implicit Euler)
  double sensor_noise_m = 0.015e-3;          // m, standard deviation of each reading's Gaussian noise
  double sensor_resolution_m = 0.01e-3;      // m, quantisation step of the readings (0: none)
  double sensor_range_min_m = 0.0;           // m, a distance below this reads NaN
  double sensor_range_max_m = 10.0e-3;       // m, a distance above this reads NaN
  /// Throws ParameterError naming the field and its value.
  void validate() const;
};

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

/// The true array and its sensors. step() and read_sensors() neither allocate nor throw.
class MagnetArrayPlant {
 public:
  /// Validates the parameters; the sensor noise is drawn from a generator seeded with `seed`.
  MagnetArrayPlant(const MagnetPlantParams& params, std::uint64_t seed, double gap_left_m = 1.0e-3,
                   double gap_right_m = 1.0e-3);
  /// Puts the array at these gaps (m, clamped to >= 0), at rest; clears all faults and disturbances.
  void reset(double gap_left_m, double gap_right_m);
  /// Advances by duration_s with the PWM commands held (clamped to +-pwm_max, NaN reads as 0).
  void step(double pwm_left, double pwm_right, double duration_s);
  /// Samples both sensors (noise, quantisation, range, injected faults).
  MagnetMeasurement read_sensors();

  double gap_m(MagnetSide s) const { return side(s).gap; }
  double velocity_m_per_s(MagnetSide s) const { return side(s).velocity; }
  double current_a(MagnetSide s) const { return side(s).current; }
  /// Magnetic attraction on that half now (N).
  double magnet_force_n(MagnetSide s) const;
  double time_s() const { return time_; }
  const MagnetPlantParams& params() const { return p_; }

  /// Stall fault: the motor's screw stops (no motion, stall current).
  void set_motor_stalled(MagnetSide s, bool stalled) { side(s).stalled = stalled; }
  /// Sensor fault: stuck (holds its last reading), out_of_range (NaN), bias (adds bias_m).
  void set_sensor_fault(MagnetSide s, MagnetSensorFault fault, double bias_m = 0.0);
  /// Disturbance: scales the magnetic force of both halves (e.g. 1.3 for thicker steel).
  void set_magnet_force_scale(double scale) { force_scale_ = scale; }
  /// The foot's sole is this far from the steel under that side's sensor (m, >= 0; infinity: no
  /// steel): the sensor reads gap + distance, and the magnets pull on the bar across both.
  void set_steel_distance(MagnetSide s, double distance_m) { side(s).steel = distance_m; }

  /// F(g) of one half for these parameters (N).
  static double magnet_force(const MagnetPlantParams& params, double gap_m);

 private:
  struct Side {
    double gap = 0.0;       // m
    double velocity = 0.0;  // m/s, positive away from the steel
    double current = 0.0;   // A
    bool stalled = false;
    MagnetSensorFault sensor_fault = MagnetSensorFault::none;
    double bias = 0.0;
    double last_reading = 0.0;
    bool have_reading = false;
    double steel = 0.0;     // m, from the sole to the steel under this side
  };
  Side& side(MagnetSide s) { return sides_[static_cast<int>(s)]; }
  const Side& side(MagnetSide s) const { return sides_[static_cast<int>(s)]; }
  void substep(int index, double voltage, double h);
  double read_one(int index);

  MagnetPlantParams p_;
  std::array<Side, 2> sides_{};
  double transmission_ = 0.0;  // rad of motor per m of travel
  double mass_ = 0.0;          // kg per side, with the reflected rotor inertia
  double force_scale_ = 1.0;
  double time_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

/// The controller's choices. Both PIDs work on gaps in millimetres and output PWM counts.
struct MagnetControlParams {
  double period_s = 1.0e-3;               // s, update() is called at this rate
  double untouched_gap_m = 1.0e-3;        // m, the untouched-mode gap
  double released_gap_m = 6.0e-3;         // m, where a released array is lifted to (config/robot.yaml magnets)
  double pwm_limit = 255.0;               // PWM counts, limit of each side's command
  // One per side on its own gap: kp PWM/mm, ki PWM/(mm s). (The public firmware: 40, 10, 0, one sensor.)
  PidGains side_pid{.kp = 300.0, .ki = 600.0, .output_min = -255.0, .output_max = 255.0};
  // Levelling, on g_left - g_right (mm, set point 0): its output is added left and subtracted right.
  // Stiffer than the per-side loops: the tilt must stay within 0.1 mm, the heave rides on the feedforward.
  PidGains level_pid{.kp = 1500.0, .ki = 3000.0, .output_min = -150.0, .output_max = 150.0};
  double rate_feedforward = 18.0;         // PWM per mm/s of set-point ramp, added to both sides (no-load: 20)
  double lift_rate_m_per_s = 6.0e-3;      // m/s, set-point ramp away from the steel
  double lower_rate_m_per_s = 8.0e-3;     // m/s, set-point ramp towards the steel
  double filter_alpha = 0.3;              // weight of a new reading in the gap filter (1: none)
  double settle_band_m = 0.05e-3;         // m, untouched once both filtered gaps are this close to the set point
  int settle_samples = 20;                // samples in the band before reporting untouched
  double contact_zone_m = 0.05e-3;        // m, a side whose filtered gap is below this presses into contact
  double contact_tolerance_m = 0.03e-3;   // m, both filtered gaps below this ...
  int contact_confirm_samples = 10;       // ... for this many samples, while pressing: touched
  double press_pwm = 80.0;                // PWM counts, downward drive of a side in the contact zone
  double hold_pwm = 20.0;                 // PWM counts, downward command holding contact
  double valid_min_m = -0.2e-3;           // m, readings below this (or NaN) are out of range
  double valid_max_m = 10.0e-3;           // m, readings above this are out of range
  int out_of_range_samples = 3;           // consecutive invalid readings: sensor_out_of_range
  int stuck_samples = 20;                 // identical readings in a row: sensor_stuck (the noise makes a live sensor change)
  double disagree_tolerance_m = 0.3e-3;   // m, |left - right| beyond this ...
  int disagree_samples = 3;               // ... this many samples in a row: sensor_disagree
  double stall_pwm = 180.0;               // PWM counts, a command at least this large ...
  int stall_samples = 20;                 // ... for this many samples (<= 100) ...
  double stall_motion_m = 0.06e-3;        // m, ... that moved the gap (mean of 8 readings) less than this: motor_stalled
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

/// One controller period of a simulated run. Gaps in m, PWM in counts, status a MagnetStatus.
struct MagnetSample {
  double t, gap_left_true, gap_right_true, gap_left_measured, gap_right_measured, pwm_left, pwm_right;
  int status;
};

struct MagnetRunResult {
  std::vector<MagnetSample> samples;  // 1 kHz
  double settle_s = -1.0;             // to untouched: from then on both true gaps within +-0.1 mm of the set point (-1: never)
  double min_gap_mm = 0.0;            // smallest true gap after both sides lifted off (> 0.02 mm); over the run for touched
  bool retouched = false;             // a side came back to contact after it had lifted off
  double side_mismatch_mm = 0.0;      // max |g_left - g_right| after settling (or touching; over the run if neither)
  double max_side_mismatch_mm = 0.0;  // max |g_left - g_right| over the whole run
  double touch_s = -1.0;              // to touched: time the controller confirmed contact (-1: never)
  double touch_true_s = -1.0;         // to touched: first time both true gaps were 0
  double final_gap_left_mm = 0.0, final_gap_right_mm = 0.0;
  MagnetStatus final_status = MagnetStatus::moving;
  MagnetFault fault = MagnetFault::none;
  std::string reason;
  std::uint64_t seed = 0;
};

/// A step disturbance: at time_s the magnetic force of both halves is scaled by force_scale.
struct MagnetDisturbance {
  double time_s = -1.0;      // s, < 0: none
  double force_scale = 1.0;
};

/// Starts at rest in `from` (1 mm or 0 mm, controller holding), commands `to` at t = 0 and runs
/// duration_s at the controller's period. Throws ParameterError on bad parameters.
MagnetRunResult simulate_transition(MagnetMode from, MagnetMode to, double duration_s, std::uint64_t seed,
                                    const MagnetPlantParams& plant = {}, const MagnetControlParams& control = {},
                                    const MagnetDisturbance& disturbance = {});

struct FaultRunResult {
  MagnetFault injected = MagnetFault::none;
  MagnetFault detected = MagnetFault::none;
  MagnetSide injected_side = MagnetSide::left;
  MagnetFaultSide detected_side = MagnetFaultSide::none;
  double t_fault_s = 0.0;              // s, when the fault was injected
  double detect_ms = -1.0;             // ms from injection to detection (-1: not detected)
  double motion_after_detect_mm = 0.0; // largest change of a true gap after detection
  bool safe = false;                   // detected, and no true gap moved more than 0.05 mm after detection
  MagnetStatus final_status = MagnetStatus::moving;
  std::string reason;
  std::vector<MagnetSample> samples;
};

/// Injects `fault` on the side picked by the seed, at a seeded time: the sensor faults (stuck,
/// out of range, a bias of +-0.5 mm for disagree) while holding untouched at 0.2-0.21 s; the motor
/// stall during the lift from touched to untouched at 0.06-0.08 s. Runs 0.3 s past the fault.
/// `none` runs the untouched hold without a fault (for false alarms).
FaultRunResult simulate_fault(MagnetFault fault, std::uint64_t seed, const MagnetPlantParams& plant = {},
                              const MagnetControlParams& control = {});

}  // namespace ara::control
