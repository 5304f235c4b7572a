#pragma once
// The simulated magnet array (paper section III-B): a plant model of one array (a bar lifted by two
// DC motors on lead screws, one gap sensor at each side) and a runner that closes the loop with the
// distance controller, control::MagnetArrayController, unchanged. Gaps are in metres (SI); the run
// summaries' *_mm fields are in millimetres, as named.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "ara/control/magnet.hpp"
#include "ara/core/params.hpp"

namespace ara::sim {

/// Faults the plant's distance sensors can be given.
enum class MagnetSensorFault { none, stuck, out_of_range, bias };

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
  double moving_mass_kg = 1.2;
  double supply_voltage_v = 12.0;
  double pwm_max = 255.0;
  double armature_resistance_ohm = 4.0;
  double motor_constant = 0.01;
  double rotor_inertia_kgm2 = 5.0e-8;
  double gear_ratio = 30.0;
  double screw_lead_m = 2.0e-3;
  double screw_efficiency = 0.4;
  double coulomb_friction_n = 10.0;
  double viscous_friction_n_s_per_m = 500.0;
  std::array<double, 2> motor_constant_scale{1.0, 1.0};
  std::array<double, 2> friction_scale{1.0, 1.0};
  double step_s = 1.0e-4;
  double sensor_noise_m = 0.015e-3;
  double sensor_resolution_m = 0.01e-3;
  double sensor_range_min_m = 0.0;
  double sensor_range_max_m = 10.0e-3;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, moving_mass_kg, "kg", "the whole array (bar and magnets)");
    ARA_PARAM(v, supply_voltage_v, "V", "at |PWM| = pwm_max");
    ARA_PARAM(v, pwm_max, "PWM counts", "for the full supply voltage");
    ARA_PARAM(v, armature_resistance_ohm, "ohm", "per motor");
    ARA_PARAM(v, motor_constant, "N m/A", "= V s/rad (Kt = Ke), per motor");
    ARA_PARAM(v, rotor_inertia_kgm2, "kg m^2", "rotor and gearbox input, at the motor shaft");
    ARA_PARAM(v, gear_ratio, "", "motor turns per screw turn");
    ARA_PARAM(v, screw_lead_m, "m", "of travel per screw turn");
    ARA_PARAM(v, screw_efficiency, "", "forward efficiency of the screw thread, (0, 1]");
    ARA_PARAM(v, coulomb_friction_n, "N", "per side, load-independent part");
    ARA_PARAM(v, viscous_friction_n_s_per_m, "N s/m", "per side");
    ARA_PARAM(v, motor_constant_scale, "", "per side (left, right): multiplies Kt = Ke");
    ARA_PARAM(v, friction_scale, "", "per side: multiplies both friction terms");
    ARA_PARAM(v, step_s, "s", "internal integration step (semi-implicit Euler)");
    ARA_PARAM(v, sensor_noise_m, "m", "standard deviation of each reading's Gaussian noise");
    ARA_PARAM(v, sensor_resolution_m, "m", "quantisation step of the readings (0: none)");
    ARA_PARAM(v, sensor_range_min_m, "m", "a distance below this reads NaN");
    ARA_PARAM(v, sensor_range_max_m, "m", "a distance above this reads NaN");
  }

  /// Throws ParameterError naming the field and its value.
  void validate() const;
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
  control::MagnetMeasurement read_sensors();

  double gap_m(control::MagnetSide s) const { return side(s).gap; }
  double velocity_m_per_s(control::MagnetSide s) const { return side(s).velocity; }
  double current_a(control::MagnetSide s) const { return side(s).current; }
  /// Magnetic attraction on that half now (N).
  double magnet_force_n(control::MagnetSide s) const;
  double time_s() const { return time_; }
  const MagnetPlantParams& params() const { return p_; }

  /// Stall fault: the motor's screw stops (no motion, stall current).
  void set_motor_stalled(control::MagnetSide s, bool stalled) { side(s).stalled = stalled; }
  /// Sensor fault: stuck (holds its last reading), out_of_range (NaN), bias (adds bias_m).
  void set_sensor_fault(control::MagnetSide s, MagnetSensorFault fault, double bias_m = 0.0);
  /// Disturbance: scales the magnetic force of both halves (e.g. 1.3 for thicker steel).
  void set_magnet_force_scale(double scale) { force_scale_ = scale; }
  /// The foot's sole is this far from the steel under that side's sensor (m, >= 0; infinity: no
  /// steel): the sensor reads gap + distance, and the magnets pull on the bar across both.
  void set_steel_distance(control::MagnetSide s, double distance_m) { side(s).steel = distance_m; }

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
  Side& side(control::MagnetSide s) { return sides_[static_cast<int>(s)]; }
  const Side& side(control::MagnetSide s) const { return sides_[static_cast<int>(s)]; }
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

/// One controller period of a simulated run. Gaps in m, PWM in counts, status a control::MagnetStatus.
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
  control::MagnetStatus final_status = control::MagnetStatus::moving;
  control::MagnetFault fault = control::MagnetFault::none;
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
MagnetRunResult simulate_transition(control::MagnetMode from, control::MagnetMode to, double duration_s, std::uint64_t seed,
                                    const MagnetPlantParams& plant = {}, const control::MagnetControlParams& control = {},
                                    const MagnetDisturbance& disturbance = {});

struct FaultRunResult {
  control::MagnetFault injected = control::MagnetFault::none;
  control::MagnetFault detected = control::MagnetFault::none;
  control::MagnetSide injected_side = control::MagnetSide::left;
  control::MagnetFaultSide detected_side = control::MagnetFaultSide::none;
  double t_fault_s = 0.0;              // s, when the fault was injected
  double detect_ms = -1.0;             // ms from injection to detection (-1: not detected)
  double motion_after_detect_mm = 0.0; // largest change of a true gap after detection
  bool safe = false;                   // detected, and no true gap moved more than 0.05 mm after detection
  control::MagnetStatus final_status = control::MagnetStatus::moving;
  std::string reason;
  std::vector<MagnetSample> samples;
};

/// Injects `fault` on the side picked by the seed, at a seeded time: a stuck or out-of-range
/// sensor while holding untouched at 0.2-0.21 s; a bias of +-0.5 mm (disagree) while touching
/// down from untouched, at 0.02-0.03 s (where a disagreement is a fault at once; hovering, it is
/// ridden out like a rocking foot's tilt); the motor stall during the lift from
/// touched to untouched at 0.06-0.08 s. Runs 0.3 s past the fault.
/// `none` runs the untouched hold without a fault (for false alarms).
FaultRunResult simulate_fault(control::MagnetFault fault, std::uint64_t seed, const MagnetPlantParams& plant = {},
                              const control::MagnetControlParams& control = {});

}  // namespace ara::sim
