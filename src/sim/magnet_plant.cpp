#include "ara/sim/magnet_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::sim {

using control::MagnetArrayController;
using control::MagnetCommand;
using control::MagnetControlParams;
using control::MagnetFault;
using control::MagnetMeasurement;
using control::MagnetMode;
using control::MagnetSide;
using control::MagnetStatus;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMm = 1.0e3;  // m -> mm

}  // namespace

// ---------------------------------------------------------------------------------------------
// Plant

void MagnetPlantParams::validate() const {
  core::require_positive("magnet_plant.magnet_force_contact_n", magnet_force_contact_n);
  core::require_positive("magnet_plant.magnet_gap_scale_m", magnet_gap_scale_m);
  core::require_positive("magnet_plant.moving_mass_kg", moving_mass_kg);
  core::require_positive("magnet_plant.supply_voltage_v", supply_voltage_v);
  core::require_positive("magnet_plant.pwm_max", pwm_max);
  core::require_positive("magnet_plant.armature_resistance_ohm", armature_resistance_ohm);
  core::require_positive("magnet_plant.motor_constant", motor_constant);
  core::require_positive("magnet_plant.rotor_inertia_kgm2", rotor_inertia_kgm2);
  core::require_positive("magnet_plant.gear_ratio", gear_ratio);
  core::require_positive("magnet_plant.screw_lead_m", screw_lead_m);
  core::require_positive("magnet_plant.screw_efficiency", screw_efficiency);
  core::require_in_range("magnet_plant.screw_efficiency", screw_efficiency, 0.0, 1.0);
  core::require_non_negative("magnet_plant.coulomb_friction_n", coulomb_friction_n);
  core::require_non_negative("magnet_plant.viscous_friction_n_s_per_m", viscous_friction_n_s_per_m);
  core::require_positive("magnet_plant.motor_constant_scale[0]", motor_constant_scale[0]);
  core::require_positive("magnet_plant.motor_constant_scale[1]", motor_constant_scale[1]);
  core::require_non_negative("magnet_plant.friction_scale[0]", friction_scale[0]);
  core::require_non_negative("magnet_plant.friction_scale[1]", friction_scale[1]);
  core::require_positive("magnet_plant.step_s", step_s);
  core::require_in_range("magnet_plant.step_s", step_s, 0.0, 1.0e-3);
  core::require_non_negative("magnet_plant.sensor_noise_m", sensor_noise_m);
  core::require_non_negative("magnet_plant.sensor_resolution_m", sensor_resolution_m);
  core::require_ordered("magnet_plant.sensor_range_min_m", sensor_range_min_m, "magnet_plant.sensor_range_max_m",
                        sensor_range_max_m);
}

double MagnetArrayPlant::magnet_force(const MagnetPlantParams& p, double gap_m) {
  const double s = 1.0 + std::max(gap_m, 0.0) / p.magnet_gap_scale_m;
  return p.magnet_force_contact_n / (s * s);
}

MagnetArrayPlant::MagnetArrayPlant(const MagnetPlantParams& params, std::uint64_t seed, double gap_left_m,
                                   double gap_right_m)
    : p_(params), rng_(seed) {
  p_.validate();
  core::require_non_negative("magnet_plant initial gap_left_m", gap_left_m);
  core::require_non_negative("magnet_plant initial gap_right_m", gap_right_m);
  transmission_ = p_.gear_ratio * 2.0 * std::numbers::pi / p_.screw_lead_m;
  mass_ = 0.5 * p_.moving_mass_kg + p_.rotor_inertia_kgm2 * transmission_ * transmission_;
  reset(gap_left_m, gap_right_m);
}

void MagnetArrayPlant::reset(double gap_left_m, double gap_right_m) {
  const double g[2] = {gap_left_m, gap_right_m};
  for (int i = 0; i < 2; ++i) {
    sides_[i] = Side{};
    sides_[i].gap = std::isfinite(g[i]) ? std::max(g[i], 0.0) : 0.0;
  }
  force_scale_ = 1.0;
  time_ = 0.0;
}

double MagnetArrayPlant::magnet_force_n(MagnetSide s) const { return force_scale_ * magnet_force(p_, side(s).gap); }

void MagnetArrayPlant::set_sensor_fault(MagnetSide s, MagnetSensorFault fault, double bias_m) {
  Side& d = side(s);
  d.sensor_fault = fault;
  d.bias = fault == MagnetSensorFault::bias && std::isfinite(bias_m) ? bias_m : 0.0;
}

void MagnetArrayPlant::step(double pwm_left, double pwm_right, double duration_s) {
  if (!(duration_s > 0) || !std::isfinite(duration_s)) return;
  const double pwm[2] = {pwm_left, pwm_right};
  double voltage[2];
  for (int i = 0; i < 2; ++i) {
    const double u = std::isfinite(pwm[i]) ? std::clamp(pwm[i], -p_.pwm_max, p_.pwm_max) : 0.0;
    voltage[i] = u / p_.pwm_max * p_.supply_voltage_v;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(duration_s / p_.step_s - 1e-9)));
  const double h = duration_s / n;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 2; ++i) substep(i, voltage[i], h);
  time_ += duration_s;
}

// One side, one internal step: semi-implicit Euler, the electrical and viscous damping implicit,
// Coulomb friction with sticking, and the steel as a hard stop at g = 0.
void MagnetArrayPlant::substep(int i, double voltage, double h) {
  Side& s = sides_[i];
  const double k = p_.motor_constant * p_.motor_constant_scale[i];  // Kt = Ke
  const double r = p_.armature_resistance_ohm;
  if (s.stalled) {
    s.velocity = 0.0;
    s.current = voltage / r;
    return;
  }
  const double magnet = force_scale_ * magnet_force(p_, s.gap + s.steel);
  const double drive = k * transmission_ / r * voltage;  // N, before the back-EMF
  const double damping = k * k * transmission_ * transmission_ / r + p_.friction_scale[i] * p_.viscous_friction_n_s_per_m;
  const double load_friction = 1.0 / p_.screw_efficiency - 1.0;
  const double coulomb = p_.friction_scale[i] * (p_.coulomb_friction_n + load_friction * magnet);
  const double external = drive - magnet;  // positive lifts
  double v = s.velocity;
  if (v == 0.0) {
    if (std::abs(external) > coulomb)
      v = h * (external - std::copysign(coulomb, external)) / (mass_ + h * damping);
  } else {
    const double next = (mass_ * v + h * (external - std::copysign(coulomb, v))) / (mass_ + h * damping);
    v = next * v < 0.0 ? 0.0 : next;  // friction stops the screw rather than reversing it
  }
  s.gap += h * v;
  if (s.gap <= 0.0) {
    s.gap = 0.0;
    if (v < 0.0) v = 0.0;
  }
  s.velocity = v;
  s.current = (voltage - k * transmission_ * v) / r;
}

double MagnetArrayPlant::read_one(int i) {
  Side& s = sides_[i];
  double reading;
  if (s.sensor_fault == MagnetSensorFault::stuck && s.have_reading) {
    reading = s.last_reading;
  } else if (s.sensor_fault == MagnetSensorFault::out_of_range) {
    reading = kNaN;
  } else {
    const double distance = s.gap + s.steel + s.bias;
    if (distance < p_.sensor_range_min_m || distance > p_.sensor_range_max_m) {
      reading = kNaN;
    } else {
      reading = distance + p_.sensor_noise_m * noise_(rng_);
      if (p_.sensor_resolution_m > 0) reading = std::round(reading / p_.sensor_resolution_m) * p_.sensor_resolution_m;
    }
  }
  s.last_reading = reading;
  s.have_reading = true;
  return reading;
}

MagnetMeasurement MagnetArrayPlant::read_sensors() {
  const double left = read_one(0);
  const double right = read_one(1);
  return {left, right};
}

// ---------------------------------------------------------------------------------------------
// Simulation runner

namespace {

constexpr double kLiftOffMm = 0.02;     // a side has lifted off once its true gap exceeds this
constexpr double kGoalBandMm = 0.1;     // settle band of the goal (true gaps)
constexpr double kSafeMotionMm = 0.05;  // a fault hold is safe if no true gap moves more than this

MagnetSample sample_of(double t, const MagnetArrayPlant& plant, const MagnetMeasurement& m, const MagnetCommand& c,
                       MagnetStatus status) {
  return {t, plant.gap_m(MagnetSide::left), plant.gap_m(MagnetSide::right), m.gap_left_m, m.gap_right_m,
          c.pwm_left, c.pwm_right, static_cast<int>(status)};
}

void summarise(MagnetRunResult& r, MagnetMode to, double target_mm) {
  const auto& s = r.samples;
  if (s.empty()) return;
  const std::size_t n = s.size();
  if (to == MagnetMode::untouched) {
    std::size_t first_ok = n;
    for (std::size_t k = n; k-- > 0;) {
      const bool ok = std::abs(s[k].gap_left_true * kMm - target_mm) <= kGoalBandMm &&
                      std::abs(s[k].gap_right_true * kMm - target_mm) <= kGoalBandMm;
      if (!ok) break;
      first_ok = k;
    }
    r.settle_s = first_ok < n ? s[first_ok].t : -1.0;
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      if (r.touch_s < 0 && s[k].status == static_cast<int>(MagnetStatus::touched)) r.touch_s = s[k].t;
      if (r.touch_true_s < 0 && s[k].gap_left_true <= 0.0 && s[k].gap_right_true <= 0.0) r.touch_true_s = s[k].t;
    }
  }
  bool lifted[2] = {false, false};
  r.min_gap_mm = std::numeric_limits<double>::infinity();
  const double after = to == MagnetMode::untouched ? r.settle_s : r.touch_s;
  r.side_mismatch_mm = 0.0;
  r.max_side_mismatch_mm = 0.0;
  for (const MagnetSample& x : s) {
    const double g[2] = {x.gap_left_true * kMm, x.gap_right_true * kMm};
    for (int i = 0; i < 2; ++i) {
      if (lifted[i] && g[i] <= 0.0) r.retouched = true;
      if (g[i] > kLiftOffMm) lifted[i] = true;
    }
    if (to == MagnetMode::touched || (lifted[0] && lifted[1])) r.min_gap_mm = std::min({r.min_gap_mm, g[0], g[1]});
    const double mismatch = std::abs(g[0] - g[1]);
    r.max_side_mismatch_mm = std::max(r.max_side_mismatch_mm, mismatch);
    if (after < 0 || x.t >= after) r.side_mismatch_mm = std::max(r.side_mismatch_mm, mismatch);
  }
  if (!std::isfinite(r.min_gap_mm)) r.min_gap_mm = 0.0;  // never lifted off
  if (to == MagnetMode::touched) r.retouched = false;    // contact is the goal there
  r.final_gap_left_mm = s.back().gap_left_true * kMm;
  r.final_gap_right_mm = s.back().gap_right_true * kMm;
}

}  // namespace

MagnetRunResult simulate_transition(MagnetMode from, MagnetMode to, double duration_s, std::uint64_t seed,
                                    const MagnetPlantParams& plant_params, const MagnetControlParams& control_params,
                                    const MagnetDisturbance& disturbance) {
  core::require_positive("simulate_transition duration_s", duration_s);
  core::require_positive("magnet_disturbance.force_scale", disturbance.force_scale);
  const double start_gap = from == MagnetMode::untouched ? control_params.untouched_gap_m : 0.0;
  MagnetArrayController controller(control_params);
  MagnetArrayPlant plant(plant_params, seed, start_gap, start_gap);
  controller.reset(from);
  controller.set_target(to);
  const double dt = control_params.period_s;
  const auto steps = static_cast<std::size_t>(std::llround(duration_s / dt));
  MagnetRunResult r;
  r.seed = seed;
  r.samples.reserve(steps);
  bool disturbed = false;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (!disturbed && disturbance.time_s >= 0 && t >= disturbance.time_s) {
      plant.set_magnet_force_scale(disturbance.force_scale);
      disturbed = true;
    }
    const MagnetMeasurement m = plant.read_sensors();
    const MagnetCommand c = controller.update(m);
    r.samples.push_back(sample_of(t, plant, m, c, controller.status()));
    plant.step(c.pwm_left, c.pwm_right, dt);
  }
  r.final_status = controller.status();
  r.fault = controller.fault();
  r.reason = controller.reason();
  summarise(r, to, control_params.untouched_gap_m * kMm);
  return r;
}

FaultRunResult simulate_fault(MagnetFault fault, std::uint64_t seed, const MagnetPlantParams& plant_params,
                              const MagnetControlParams& control_params) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  FaultRunResult r;
  r.injected = fault;
  r.injected_side = (seed & 1U) ? MagnetSide::right : MagnetSide::left;
  const bool stall = fault == MagnetFault::motor_stalled;
  const bool touch_down = fault == MagnetFault::sensor_disagree;
  const double t_inject = stall ? 0.06 + 0.02 * unit(rng) : touch_down ? 0.02 + 0.01 * unit(rng) : 0.2 + 0.01 * unit(rng);
  const double bias = (unit(rng) < 0.5 ? -0.5e-3 : 0.5e-3);
  const MagnetMode from = stall ? MagnetMode::touched : MagnetMode::untouched;
  const double start_gap = from == MagnetMode::untouched ? control_params.untouched_gap_m : 0.0;

  MagnetArrayController controller(control_params);
  MagnetArrayPlant plant(plant_params, seed, start_gap, start_gap);
  controller.reset(from);
  controller.set_target(touch_down ? MagnetMode::touched : MagnetMode::untouched);
  const double dt = control_params.period_s;
  const auto steps = static_cast<std::size_t>(std::llround((t_inject + 0.3) / dt));
  r.samples.reserve(steps);
  bool injected = false;
  double t_detect = -1.0;
  double ref[2] = {0.0, 0.0};
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (!injected && t >= t_inject) {
      injected = true;
      r.t_fault_s = t;
      switch (fault) {
        case MagnetFault::sensor_stuck: plant.set_sensor_fault(r.injected_side, MagnetSensorFault::stuck); break;
        case MagnetFault::sensor_out_of_range:
          plant.set_sensor_fault(r.injected_side, MagnetSensorFault::out_of_range);
          break;
        case MagnetFault::sensor_disagree: plant.set_sensor_fault(r.injected_side, MagnetSensorFault::bias, bias); break;
        case MagnetFault::motor_stalled: plant.set_motor_stalled(r.injected_side, true); break;
        case MagnetFault::none: break;
      }
    }
    const MagnetMeasurement m = plant.read_sensors();
    const MagnetCommand c = controller.update(m);
    r.samples.push_back(sample_of(t, plant, m, c, controller.status()));
    const double g[2] = {plant.gap_m(MagnetSide::left), plant.gap_m(MagnetSide::right)};
    if (t_detect < 0 && controller.status() == MagnetStatus::fault) {
      t_detect = t;
      ref[0] = g[0];
      ref[1] = g[1];
    }
    if (t_detect >= 0)
      r.motion_after_detect_mm = std::max({r.motion_after_detect_mm, std::abs(g[0] - ref[0]) * kMm, std::abs(g[1] - ref[1]) * kMm});
    plant.step(c.pwm_left, c.pwm_right, dt);
  }
  // The last step's motion, after the final sample.
  if (t_detect >= 0)
    for (int i = 0; i < 2; ++i)
      r.motion_after_detect_mm =
          std::max(r.motion_after_detect_mm, std::abs(plant.gap_m(static_cast<MagnetSide>(i)) - ref[i]) * kMm);
  r.detected = controller.fault();
  r.detected_side = controller.fault_side();
  r.detect_ms = t_detect >= 0 ? (t_detect - r.t_fault_s) * 1e3 : -1.0;
  if (t_detect >= 0 && fault == MagnetFault::none) r.detect_ms = t_detect * 1e3;  // a false alarm: from the start
  r.safe = t_detect >= 0 && r.motion_after_detect_mm <= kSafeMotionMm;
  r.final_status = controller.status();
  r.reason = controller.reason();
  return r;
}

}  // namespace ara::sim
