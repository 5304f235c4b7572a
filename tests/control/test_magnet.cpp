// Magnet-array distance control: the plant, the controller's goals against the plant's true state,
// fault detection, validation, and no allocation in the control step.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ara/control/magnet.hpp"
#include "ara/core/error.hpp"
#include "ara/sim/magnet_plant.hpp"

// Every allocation in this test binary is counted, so a loop can show that it allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Not inlined: GCC would otherwise see malloc/free across the new/delete pair and warn.
[[gnu::noinline]] void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) { return ::operator new(size); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace ara::control;
using namespace ara::sim;  // the plant and the runner

namespace {

constexpr double kMm = 1e-3;
const std::vector<std::uint64_t> kSeeds = {1, 2, 3, 5, 8, 13, 21, 34, 55, 89};

MagnetPlantParams backdrivable_plant() {
  MagnetPlantParams p;
  p.screw_efficiency = 0.85;  // a ball screw: the magnets back-drive it, the controller must hold
  return p;
}

// The plant and the controller wired as the runner does, for tests that need the loop itself.
struct Rig {
  MagnetArrayPlant plant;
  MagnetArrayController controller;
  MagnetCommand last{};
  Rig(const MagnetPlantParams& pp, const MagnetControlParams& cp, std::uint64_t seed, MagnetMode start)
      : plant(pp, seed, start == MagnetMode::untouched ? cp.untouched_gap_m : 0.0,
              start == MagnetMode::untouched ? cp.untouched_gap_m : 0.0),
        controller(cp) {
    controller.reset(start);
  }
  void step() {
    last = controller.update(plant.read_sensors());
    plant.step(last.pwm_left, last.pwm_right, controller.params().period_s);
  }
  double gap(MagnetSide s) const { return plant.gap_m(s); }
};

template <class F>
void expect_parameter_error(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no ParameterError for " << field;
  } catch (const ara::core::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Plant

TEST(MagnetPlant, ForceCurveGrowsSharplyAsTheGapCloses) {
  const MagnetPlantParams p;
  EXPECT_DOUBLE_EQ(MagnetArrayPlant::magnet_force(p, 0.0), 200.0);
  EXPECT_DOUBLE_EQ(MagnetArrayPlant::magnet_force(p, 1 * kMm), 50.0);
  double last = std::numeric_limits<double>::infinity();
  for (double g = 0; g <= 5 * kMm; g += 0.05 * kMm) {
    const double f = MagnetArrayPlant::magnet_force(p, g);
    EXPECT_LT(f, last);
    last = f;
  }
  // Four times the pull at contact than at the untouched gap; a twentieth at 3.5 mm.
  EXPECT_GT(MagnetArrayPlant::magnet_force(p, 0) / MagnetArrayPlant::magnet_force(p, 3.5 * kMm), 20.0);
}

TEST(MagnetPlant, SelfLockingScrewHoldsWithoutPowerAndBallScrewDoesNot) {
  MagnetArrayPlant locked(MagnetPlantParams{}, 1, 1 * kMm, 1 * kMm);
  locked.step(0, 0, 1.0);
  EXPECT_DOUBLE_EQ(locked.gap_m(MagnetSide::left), 1 * kMm);
  EXPECT_DOUBLE_EQ(locked.gap_m(MagnetSide::right), 1 * kMm);
  // A ball screw creeps (PWM 0 shorts the motor, which brakes it) and ends on the steel.
  MagnetArrayPlant free(backdrivable_plant(), 1, 1 * kMm, 1 * kMm);
  free.step(0, 0, 1.0);
  EXPECT_LT(free.gap_m(MagnetSide::left), 0.9 * kMm);
  free.step(0, 0, 10.0);
  EXPECT_EQ(free.gap_m(MagnetSide::left), 0.0);
  EXPECT_EQ(free.gap_m(MagnetSide::right), 0.0);
}

TEST(MagnetPlant, SteelIsAHardStopAndTheMotorsMoveAtTheirSpeed) {
  MagnetArrayPlant plant(MagnetPlantParams{}, 1, 1 * kMm, 1 * kMm);
  for (int i = 0; i < 500; ++i) {
    plant.step(-255, -255, 1e-3);
    ASSERT_GE(plant.gap_m(MagnetSide::left), 0.0);
    ASSERT_GE(plant.gap_m(MagnetSide::right), 0.0);
  }
  EXPECT_EQ(plant.gap_m(MagnetSide::left), 0.0);
  EXPECT_EQ(plant.velocity_m_per_s(MagnetSide::left), 0.0);
  // Pressed on the steel the motor is stalled: current V / R.
  EXPECT_NEAR(plant.current_a(MagnetSide::left), -12.0 / 4.0, 1e-9);
  // Full PWM from contact: lifts, at no more than the no-load speed (V / Ke / transmission = 12.7 mm/s).
  plant.step(255, 255, 0.1);
  const double g = plant.gap_m(MagnetSide::left);
  EXPECT_GT(g, 0.8 * kMm);
  EXPECT_LT(g, 1.28 * kMm);
}

TEST(MagnetPlant, StalledMotorDoesNotMove) {
  MagnetArrayPlant plant(MagnetPlantParams{}, 1, 0.5 * kMm, 0.5 * kMm);
  plant.set_motor_stalled(MagnetSide::right, true);
  plant.step(200, 200, 0.05);
  EXPECT_GT(plant.gap_m(MagnetSide::left), 0.9 * kMm);
  EXPECT_DOUBLE_EQ(plant.gap_m(MagnetSide::right), 0.5 * kMm);
  EXPECT_NEAR(plant.current_a(MagnetSide::right), 200.0 / 255.0 * 12.0 / 4.0, 1e-9);
}

TEST(MagnetPlant, SensorsHaveNoiseResolutionRangeAndAreSeeded) {
  MagnetPlantParams p;
  MagnetArrayPlant plant(p, 42, 1 * kMm, 2 * kMm);
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const MagnetMeasurement m = plant.read_sensors();
    const double q = m.gap_left_m / p.sensor_resolution_m;
    ASSERT_NEAR(q, std::round(q), 1e-6);  // on the resolution grid
    sum += m.gap_left_m;
    sum2 += m.gap_left_m * m.gap_left_m;
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1 * kMm, 0.001 * kMm);
  // Quantisation adds res^2 / 12 to the variance.
  EXPECT_NEAR(sigma, std::hypot(p.sensor_noise_m, p.sensor_resolution_m / std::sqrt(12.0)), 0.002 * kMm);

  MagnetArrayPlant a(p, 7, 1 * kMm, 1 * kMm), b(p, 7, 1 * kMm, 1 * kMm), c(p, 8, 1 * kMm, 1 * kMm);
  bool differs = false;
  for (int i = 0; i < 50; ++i) {
    const MagnetMeasurement ma = a.read_sensors(), mb = b.read_sensors(), mc = c.read_sensors();
    EXPECT_EQ(ma.gap_left_m, mb.gap_left_m);
    EXPECT_EQ(ma.gap_right_m, mb.gap_right_m);
    differs |= ma.gap_left_m != mc.gap_left_m;
  }
  EXPECT_TRUE(differs);

  MagnetArrayPlant far(p, 1, 10.5 * kMm, 9.5 * kMm);
  const MagnetMeasurement m = far.read_sensors();
  EXPECT_TRUE(std::isnan(m.gap_left_m));
  EXPECT_FALSE(std::isnan(m.gap_right_m));
}

TEST(MagnetPlant, SensorFaults) {
  MagnetArrayPlant plant(MagnetPlantParams{}, 3, 1 * kMm, 1 * kMm);
  const double held = plant.read_sensors().gap_left_m;
  plant.set_sensor_fault(MagnetSide::left, MagnetSensorFault::stuck);
  plant.set_sensor_fault(MagnetSide::right, MagnetSensorFault::bias, 0.5 * kMm);
  plant.step(255, 255, 0.02);  // the array moves, the stuck sensor does not see it
  double right = 0;
  for (int i = 0; i < 100; ++i) {
    const MagnetMeasurement m = plant.read_sensors();
    EXPECT_EQ(m.gap_left_m, held);
    right += m.gap_right_m / 100;
  }
  EXPECT_NEAR(right, plant.gap_m(MagnetSide::right) + 0.5 * kMm, 0.005 * kMm);
  plant.set_sensor_fault(MagnetSide::left, MagnetSensorFault::out_of_range);
  EXPECT_TRUE(std::isnan(plant.read_sensors().gap_left_m));
  plant.set_sensor_fault(MagnetSide::left, MagnetSensorFault::none);
  EXPECT_NEAR(plant.read_sensors().gap_left_m, plant.gap_m(MagnetSide::left), 0.1 * kMm);
}

// ---------------------------------------------------------------------------------------------
// Validation

TEST(MagnetParams, PlantValidationNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double MagnetPlantParams::*field;
    const char* name;
  };
  const Case cases[] = {
      {&MagnetPlantParams::magnet_force_contact_n, "magnet_plant.magnet_force_contact_n"},
      {&MagnetPlantParams::magnet_gap_scale_m, "magnet_plant.magnet_gap_scale_m"},
      {&MagnetPlantParams::moving_mass_kg, "magnet_plant.moving_mass_kg"},
      {&MagnetPlantParams::supply_voltage_v, "magnet_plant.supply_voltage_v"},
      {&MagnetPlantParams::armature_resistance_ohm, "magnet_plant.armature_resistance_ohm"},
      {&MagnetPlantParams::motor_constant, "magnet_plant.motor_constant"},
      {&MagnetPlantParams::rotor_inertia_kgm2, "magnet_plant.rotor_inertia_kgm2"},
      {&MagnetPlantParams::gear_ratio, "magnet_plant.gear_ratio"},
      {&MagnetPlantParams::screw_lead_m, "magnet_plant.screw_lead_m"},
      {&MagnetPlantParams::screw_efficiency, "magnet_plant.screw_efficiency"},
      {&MagnetPlantParams::coulomb_friction_n, "magnet_plant.coulomb_friction_n"},
      {&MagnetPlantParams::step_s, "magnet_plant.step_s"},
      {&MagnetPlantParams::sensor_noise_m, "magnet_plant.sensor_noise_m"},
      {&MagnetPlantParams::sensor_resolution_m, "magnet_plant.sensor_resolution_m"},
  };
  for (const Case& c : cases) {
    for (double bad : {nan, -1.0, std::numeric_limits<double>::infinity()}) {
      SCOPED_TRACE(testing::Message() << c.name << " = " << bad);
      MagnetPlantParams p;
      p.*c.field = bad;
      expect_parameter_error([&] { p.validate(); }, c.name);
      expect_parameter_error([&] { MagnetArrayPlant(p, 1); }, c.name);
    }
  }
  MagnetPlantParams p;
  p.screw_efficiency = 1.5;
  expect_parameter_error([&] { p.validate(); }, "magnet_plant.screw_efficiency");
  p = {};
  p.friction_scale[1] = -0.5;
  expect_parameter_error([&] { p.validate(); }, "magnet_plant.friction_scale[1]");
  p = {};
  p.motor_constant_scale[0] = nan;
  expect_parameter_error([&] { p.validate(); }, "magnet_plant.motor_constant_scale[0]");
  p = {};
  p.sensor_range_max_m = -1;
  expect_parameter_error([&] { p.validate(); }, "magnet_plant.sensor_range_min_m");
  // The value is in the message too.
  p = {};
  p.gear_ratio = -3.25;
  try {
    p.validate();
    ADD_FAILURE();
  } catch (const ara::core::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("-3.25"), std::string::npos) << e.what();
  }
}

TEST(MagnetParams, ControlValidationNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double MagnetControlParams::*field;
    const char* name;
  };
  const Case cases[] = {
      {&MagnetControlParams::period_s, "magnet_control.period_s"},
      {&MagnetControlParams::untouched_gap_m, "magnet_control.untouched_gap_m"},
      {&MagnetControlParams::pwm_limit, "magnet_control.pwm_limit"},
      {&MagnetControlParams::rate_feedforward, "magnet_control.rate_feedforward"},
      {&MagnetControlParams::lift_rate_m_per_s, "magnet_control.lift_rate_m_per_s"},
      {&MagnetControlParams::lower_rate_m_per_s, "magnet_control.lower_rate_m_per_s"},
      {&MagnetControlParams::filter_alpha, "magnet_control.filter_alpha"},
      {&MagnetControlParams::settle_band_m, "magnet_control.settle_band_m"},
      {&MagnetControlParams::contact_zone_m, "magnet_control.contact_zone_m"},
      {&MagnetControlParams::contact_tolerance_m, "magnet_control.contact_tolerance_m"},
      {&MagnetControlParams::press_pwm, "magnet_control.press_pwm"},
      {&MagnetControlParams::hold_pwm, "magnet_control.hold_pwm"},
      {&MagnetControlParams::disagree_tolerance_m, "magnet_control.disagree_tolerance_m"},
      {&MagnetControlParams::stall_pwm, "magnet_control.stall_pwm"},
      {&MagnetControlParams::stall_motion_m, "magnet_control.stall_motion_m"},
  };
  for (const Case& c : cases) {
    for (double bad : {nan, -1.0}) {
      SCOPED_TRACE(testing::Message() << c.name << " = " << bad);
      MagnetControlParams p;
      p.*c.field = bad;
      expect_parameter_error([&] { p.validate(); }, c.name);
      expect_parameter_error([&] { MagnetArrayController{p}; }, c.name);
    }
  }
  MagnetControlParams p;
  p.side_pid.kp = nan;
  expect_parameter_error([&] { MagnetArrayController{p}; }, "magnet_control.side_pid: pid.kp");
  p = {};
  p.level_pid.ki = -2;
  expect_parameter_error([&] { p.validate(); }, "magnet_control.level_pid: pid.ki");
  p = {};
  p.stall_samples = MagnetArrayController::kMaxStallSamples + 1;
  expect_parameter_error([&] { p.validate(); }, "magnet_control.stall_samples");
  p = {};
  p.stuck_samples = 1;
  expect_parameter_error([&] { p.validate(); }, "magnet_control.stuck_samples");
  p = {};
  p.out_of_range_samples = 0;
  expect_parameter_error([&] { p.validate(); }, "magnet_control.out_of_range_samples");
  p = {};
  p.contact_tolerance_m = 2 * p.contact_zone_m;
  expect_parameter_error([&] { p.validate(); }, "magnet_control.contact_tolerance_m");
  p = {};
  p.press_pwm = 300;  // above pwm_limit
  expect_parameter_error([&] { p.validate(); }, "magnet_control.press_pwm");
  expect_parameter_error([&] { simulate_transition(MagnetMode::touched, MagnetMode::untouched, -1, 1); },
                         "duration_s");
  expect_parameter_error(
      [&] { simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1, 1, {}, {}, {0.1, nan}); },
      "magnet_disturbance.force_scale");
}

// ---------------------------------------------------------------------------------------------
// Goals, checked against the plant's true state with noise on

namespace {

// Checks the lift goals on a run's true gaps: settled within +-0.1 mm by 0.5 s, never back on the
// steel once lifted, the sides within 0.1 mm of each other after lifting off.
void expect_lift_goals(const MagnetRunResult& r, double settle_by_s = 0.5) {
  ASSERT_FALSE(r.samples.empty());
  EXPECT_GE(r.settle_s, 0.0);
  EXPECT_LE(r.settle_s, settle_by_s);
  EXPECT_FALSE(r.retouched);
  EXPECT_GT(r.min_gap_mm, 0.0);
  EXPECT_LE(r.side_mismatch_mm, 0.1);
  EXPECT_EQ(r.final_status, MagnetStatus::untouched) << r.reason;
  EXPECT_EQ(r.fault, MagnetFault::none) << r.reason;
  bool lifted[2] = {false, false};
  double worst_band = 0, worst_level = 0, min_gap = 1;
  for (const MagnetSample& s : r.samples) {
    const double g[2] = {s.gap_left_true, s.gap_right_true};
    for (int i = 0; i < 2; ++i) {
      if (lifted[i]) min_gap = std::min(min_gap, g[i]);
      if (g[i] > 0.02 * kMm) lifted[i] = true;
    }
    if (s.t >= settle_by_s) worst_band = std::max({worst_band, std::abs(g[0] - kMm), std::abs(g[1] - kMm)});
    if (lifted[0] && lifted[1]) worst_level = std::max(worst_level, std::abs(g[0] - g[1]));
  }
  EXPECT_GT(min_gap, 0.0) << "the array touched the steel again";
  EXPECT_LE(worst_band, 0.1 * kMm);
  EXPECT_LE(worst_level, 0.1 * kMm);
}

}  // namespace

TEST(MagnetControl, TouchedToUntouchedSettlesLevelAndNeverRetouches) {
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const MagnetRunResult r = simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1.0, seed);
    expect_lift_goals(r);
    EXPECT_LE(r.max_side_mismatch_mm, 0.1);
    std::printf("[ seed %2llu ] lift: settle %.3f s, min gap after lift-off %.4f mm, mismatch %.4f mm (max %.4f)\n",
                static_cast<unsigned long long>(seed), r.settle_s, r.min_gap_mm, r.side_mismatch_mm,
                r.max_side_mismatch_mm);
  }
}

TEST(MagnetControl, UntouchedToTouchedConfirmsRealContact) {
  const MagnetControlParams cp;
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const MagnetRunResult r = simulate_transition(MagnetMode::untouched, MagnetMode::touched, 1.0, seed);
    EXPECT_GT(r.touch_s, 0.0);
    EXPECT_LE(r.touch_s, 0.5);
    EXPECT_EQ(r.final_status, MagnetStatus::touched) << r.reason;
    // Confirmed only once both sides truly touch, and they stay on the steel, held with a small push.
    EXPECT_GE(r.touch_s, r.touch_true_s);
    for (const MagnetSample& s : r.samples) {
      if (s.t < r.touch_s) continue;
      ASSERT_EQ(s.gap_left_true, 0.0) << "t " << s.t;
      ASSERT_EQ(s.gap_right_true, 0.0) << "t " << s.t;
      ASSERT_EQ(s.pwm_left, -cp.hold_pwm);
      ASSERT_EQ(s.pwm_right, -cp.hold_pwm);
    }
    EXPECT_LE(r.max_side_mismatch_mm, 0.1);
    std::printf("[ seed %2llu ] touch: contact %.3f s, confirmed %.3f s, max mismatch %.4f mm\n",
                static_cast<unsigned long long>(seed), r.touch_true_s, r.touch_s, r.max_side_mismatch_mm);
  }
}

TEST(MagnetControl, RoundTripTouchThenLift) {
  for (std::uint64_t seed : {4u, 9u, 16u}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    Rig rig(MagnetPlantParams{}, MagnetControlParams{}, seed, MagnetMode::untouched);
    rig.controller.set_target(MagnetMode::touched);
    for (int k = 0; k < 500; ++k) rig.step();
    ASSERT_EQ(rig.controller.status(), MagnetStatus::touched);
    rig.controller.set_target(MagnetMode::untouched);
    bool lifted = false;
    double min_gap = 1;
    int settled_at = -1;
    for (int k = 0; k < 1000; ++k) {
      rig.step();
      const double g = std::min(rig.gap(MagnetSide::left), rig.gap(MagnetSide::right));
      if (lifted) min_gap = std::min(min_gap, g);
      lifted |= g > 0.02 * kMm;
      const bool in_band = std::abs(rig.gap(MagnetSide::left) - kMm) <= 0.1 * kMm &&
                           std::abs(rig.gap(MagnetSide::right) - kMm) <= 0.1 * kMm;
      if (!in_band) settled_at = -1;
      if (in_band && settled_at < 0) settled_at = k;
    }
    EXPECT_GT(min_gap, 0.0);
    EXPECT_GE(settled_at, 0);
    EXPECT_LE(settled_at, 500);
    EXPECT_EQ(rig.controller.status(), MagnetStatus::untouched);
  }
}

TEST(MagnetControl, BackDrivableScrewMeetsTheSameGoals) {
  for (std::uint64_t seed : {2u, 7u, 11u}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    expect_lift_goals(simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1.0, seed, backdrivable_plant()));
    const MagnetRunResult t = simulate_transition(MagnetMode::untouched, MagnetMode::touched, 1.0, seed, backdrivable_plant());
    EXPECT_GT(t.touch_s, 0.0);
    EXPECT_LE(t.touch_s, 0.5);
  }
}

// Unequal motors (the right one with 60% of the motor constant: weaker, and faster per volt) make
// the sides drift apart under independent per-side PIDs; the levelling term keeps them together.
TEST(MagnetControl, LevellingTermKeepsUnequalSidesTogether) {
  MagnetPlantParams uneven;
  uneven.motor_constant_scale = {1.0, 0.6};
  MagnetControlParams uncoupled;
  uncoupled.level_pid.kp = 0;
  uncoupled.level_pid.ki = 0;
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const MagnetRunResult with = simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1.0, seed, uneven);
    expect_lift_goals(with);
    EXPECT_LE(with.max_side_mismatch_mm, 0.1);
    const MagnetRunResult without =
        simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1.0, seed, uneven, uncoupled);
    EXPECT_GT(without.max_side_mismatch_mm, 0.1) << "the test would not show the coupling";
    const MagnetRunResult down = simulate_transition(MagnetMode::untouched, MagnetMode::touched, 1.0, seed, uneven);
    EXPECT_LE(down.max_side_mismatch_mm, 0.1);
    EXPECT_GT(down.touch_s, 0.0);
    EXPECT_LE(down.touch_s, 0.5);
    std::printf("[ seed %2llu ] uneven motors: max mismatch %.4f mm with levelling, %.4f mm without\n",
                static_cast<unsigned long long>(seed), with.max_side_mismatch_mm, without.max_side_mismatch_mm);
  }
}

// A step in the magnetic force (thicker steel under the foot): with a back-drivable screw the
// controller must actively hold against twice the pull; the gap stays within +-0.1 mm.
TEST(MagnetControl, MagneticForceStepKeepsTheBand) {
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const MagnetRunResult hold = simulate_transition(MagnetMode::untouched, MagnetMode::untouched, 1.0, seed,
                                                     backdrivable_plant(), {}, {0.3, 2.0});
    EXPECT_EQ(hold.settle_s, 0.0);  // never left the band
    EXPECT_EQ(hold.final_status, MagnetStatus::untouched);
    double worst = 0;
    for (const MagnetSample& s : hold.samples)
      worst = std::max({worst, std::abs(s.gap_left_true - kMm), std::abs(s.gap_right_true - kMm)});
    EXPECT_LE(worst, 0.1 * kMm);
    // And during the lift, with the default (self-locking) screw and the back-drivable one.
    expect_lift_goals(simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1.0, seed, {}, {}, {0.08, 1.5}));
    expect_lift_goals(simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1.0, seed, backdrivable_plant(),
                                          {}, {0.08, 1.5}));
  }
}

// ---------------------------------------------------------------------------------------------
// Faults

TEST(MagnetFaults, EachFaultIsFoundWithin50msAndTheArrayHeld) {
  for (MagnetFault fault : {MagnetFault::sensor_stuck, MagnetFault::sensor_out_of_range, MagnetFault::sensor_disagree,
                            MagnetFault::motor_stalled}) {
    for (std::uint64_t seed : kSeeds) {
      SCOPED_TRACE(testing::Message() << to_string(fault) << " seed " << seed);
      const FaultRunResult r = simulate_fault(fault, seed);
      EXPECT_EQ(r.detected, fault) << r.reason;
      EXPECT_GE(r.detect_ms, 0.0);
      EXPECT_LE(r.detect_ms, 50.0);
      EXPECT_TRUE(r.safe) << "moved " << r.motion_after_detect_mm << " mm after detection";
      EXPECT_LE(r.motion_after_detect_mm, 0.05);
      EXPECT_EQ(r.final_status, MagnetStatus::fault);
      const MagnetFaultSide expected_side =
          fault == MagnetFault::sensor_disagree ? MagnetFaultSide::both
          : r.injected_side == MagnetSide::left ? MagnetFaultSide::left
                                                : MagnetFaultSide::right;
      EXPECT_EQ(r.detected_side, expected_side);
      EXPECT_FALSE(r.reason.empty());
      if (expected_side != MagnetFaultSide::both) {
        EXPECT_NE(r.reason.find(to_string(expected_side)), std::string::npos) << r.reason;
      }
      // Held: both motors off from the detection on.
      bool after = false;
      for (const MagnetSample& s : r.samples) {
        after |= s.status == static_cast<int>(MagnetStatus::fault);
        if (after) {
          ASSERT_EQ(s.pwm_left, 0.0);
          ASSERT_EQ(s.pwm_right, 0.0);
        }
      }
      std::printf("[ seed %2llu ] %-20s detected %-20s in %4.1f ms, moved %.4f mm after: %s\n",
                  static_cast<unsigned long long>(seed), to_string(fault), to_string(r.detected), r.detect_ms,
                  r.motion_after_detect_mm, r.reason.c_str());
    }
  }
}

TEST(MagnetFaults, NoFalseAlarms) {
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const FaultRunResult r = simulate_fault(MagnetFault::none, seed);
    EXPECT_EQ(r.detected, MagnetFault::none) << r.reason;
    EXPECT_EQ(r.final_status, MagnetStatus::untouched);
    MagnetPlantParams noisy;
    noisy.sensor_noise_m = 0.02e-3;
    EXPECT_EQ(simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1.0, seed, noisy).fault, MagnetFault::none);
    EXPECT_EQ(simulate_transition(MagnetMode::untouched, MagnetMode::touched, 1.0, seed, noisy).fault, MagnetFault::none);
    // The controller's own conditions do not trip on strong or weak motors either.
    MagnetPlantParams odd;
    odd.motor_constant_scale = {1.5, 0.6};
    odd.friction_scale = {2.0, 1.0};
    EXPECT_EQ(simulate_transition(MagnetMode::touched, MagnetMode::untouched, 1.0, seed, odd).fault, MagnetFault::none);
    EXPECT_EQ(simulate_transition(MagnetMode::untouched, MagnetMode::touched, 1.0, seed, odd).fault, MagnetFault::none);
  }
}

// A released array lifts to its gap and then ignores its readings while its foot moves; set to
// touched with the sole 0.15 mm farther off the steel than when it was released, it must judge its
// motion from this phase's readings alone. With the stall check's running mean carried over from
// the lift (the reading then 0.15 mm lower), a screw going down at full speed looked stalled
// (generated mission seed 2: a motor_stalled hold at foot B's landing).
TEST(MagnetFaults, NoStallFromReadingsOfAnEarlierPhase) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    // The mission's descent commanded 200 PWM from its first sample; this plant's starts at 134-185,
    // so the threshold comes down to count them all, as there.
    MagnetControlParams cp;
    cp.stall_pwm = 120;
    Rig rig(MagnetPlantParams{}, cp, seed, MagnetMode::untouched);
    rig.controller.set_target(MagnetMode::released);
    for (int k = 0; k < 2000 && rig.controller.status() != MagnetStatus::released; ++k) rig.step();
    ASSERT_EQ(rig.controller.status(), MagnetStatus::released);
    for (int k = 0; k < 100; ++k) rig.step();
    for (const MagnetSide side : {MagnetSide::left, MagnetSide::right}) rig.plant.set_steel_distance(side, 0.15e-3);
    for (int k = 0; k < 100; ++k) rig.step();
    rig.controller.set_target(MagnetMode::touched);
    for (int k = 0; k < 2000 && rig.controller.status() == MagnetStatus::moving; ++k) {
      rig.step();
      // Near the steel the pull draws the sole flush (the mission's physics; the plant alone has none).
      if (rig.gap(MagnetSide::left) < 1e-3)
        for (const MagnetSide side : {MagnetSide::left, MagnetSide::right}) rig.plant.set_steel_distance(side, 0.0);
    }
    EXPECT_EQ(rig.controller.status(), MagnetStatus::touched) << rig.controller.reason();
    EXPECT_EQ(rig.controller.fault(), MagnetFault::none) << rig.controller.reason();
  }
}

// Hovering, the foot rocks on its wheels as the robot turns in place: in generated mission seed
// 159 one side of foot B's sole rose 0.34 mm off the steel and came down within 5 ms, faster than
// the screws follow, and the disagreement check held the robot (`sensor_disagree`, 3 samples).
// That is no fault: hovering, the levelling keeps acting, and a disagreement is a fault only once
// it outlasts disagree_hover_samples. A rocking that the levelling chases at full drive without
// moving the readings is still one (the stall check): in a survey turn it comes before a foot tips
// (generated seed 89 fell where it was not caught).
TEST(MagnetFaults, HoveringRidesOutARockingFootButNotASustainedOne) {
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    Rig rig(MagnetPlantParams{}, MagnetControlParams{}, seed, MagnetMode::untouched);
    for (int k = 0; k < 300; ++k) rig.step();
    ASSERT_EQ(rig.controller.status(), MagnetStatus::untouched);
    // Seed 159's rock, ten times, 0.2 s apart.
    for (int n = 0; n < 10; ++n) {
      rig.plant.set_steel_distance(MagnetSide::left, 0.34e-3);
      for (int k = 0; k < 5; ++k) rig.step();
      rig.plant.set_steel_distance(MagnetSide::left, 0.0);
      for (int k = 0; k < 200; ++k) rig.step();
    }
    EXPECT_EQ(rig.controller.fault(), MagnetFault::none) << rig.controller.reason();
    EXPECT_EQ(rig.controller.status(), MagnetStatus::untouched) << rig.controller.reason();
    // A sustained rocking, 0.45 mm up for 40 ms and down for 40 ms.
    for (int k = 0; k < 2000 && rig.controller.status() != MagnetStatus::fault; ++k) {
      rig.plant.set_steel_distance(MagnetSide::left, (k / 40) % 2 ? 0.0 : 0.45e-3);
      rig.step();
    }
    EXPECT_EQ(rig.controller.fault(), MagnetFault::motor_stalled) << rig.controller.reason();
    // A sensor's bias of 0.5 mm, either way, while hovering: no longer a disagreement at once, but
    // the levelling's full drive does not move the readings as fast as the stall check wants.
    for (const double bias : {0.5e-3, -0.5e-3}) {
      Rig b(MagnetPlantParams{}, MagnetControlParams{}, seed, MagnetMode::untouched);
      for (int k = 0; k < 300; ++k) b.step();
      b.plant.set_sensor_fault(MagnetSide::right, MagnetSensorFault::bias, bias);
      int k = 0;
      for (; k < 200 && b.controller.status() != MagnetStatus::fault; ++k) b.step();
      EXPECT_EQ(b.controller.status(), MagnetStatus::fault) << bias;
      EXPECT_LE(k, 50) << bias << ": " << b.controller.reason();
    }
  }
}

TEST(MagnetFaults, InvalidReadingHoldsAtOnceAndLatchesWhenItPersists) {
  MagnetArrayController c;
  c.reset(MagnetMode::touched);
  c.set_target(MagnetMode::untouched);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MagnetCommand u = c.update({0.0, 0.01e-3});
  EXPECT_GT(u.pwm_left, 0.0);  // lifting
  u = c.update({nan, 0.02e-3});
  EXPECT_EQ(u.pwm_left, 0.0);
  EXPECT_EQ(u.pwm_right, 0.0);
  EXPECT_NE(c.status(), MagnetStatus::fault);  // one glitch is not yet a fault
  u = c.update({0.01e-3, 0.0});
  EXPECT_GT(u.pwm_left, 0.0);
  for (int i = 0; i < 3; ++i) c.update({0.01e-3, 20e-3});  // right beyond valid_max_m
  EXPECT_EQ(c.status(), MagnetStatus::fault);
  EXPECT_EQ(c.fault(), MagnetFault::sensor_out_of_range);
  EXPECT_EQ(c.fault_side(), MagnetFaultSide::right);
  // Latched: targets are ignored until reset().
  c.set_target(MagnetMode::touched);
  u = c.update({0.5e-3, 0.5e-3});
  EXPECT_EQ(u.pwm_left, 0.0);
  EXPECT_EQ(c.status(), MagnetStatus::fault);
  c.reset(MagnetMode::untouched);
  EXPECT_EQ(c.fault(), MagnetFault::none);
  EXPECT_STREQ(c.reason(), "");
}

// ---------------------------------------------------------------------------------------------
// No allocation in the loop

TEST(MagnetControl, StepsDoNotAllocate) {
  Rig rig(MagnetPlantParams{}, MagnetControlParams{}, 99, MagnetMode::touched);
  rig.controller.set_target(MagnetMode::untouched);
  const long before = g_allocations.load();
  for (int k = 0; k < 400; ++k) rig.step();                     // lift
  rig.controller.set_target(MagnetMode::touched);
  for (int k = 0; k < 400; ++k) rig.step();                     // touch
  rig.controller.set_target(MagnetMode::untouched);
  for (int k = 0; k < 40; ++k) rig.step();
  rig.plant.set_motor_stalled(MagnetSide::left, true);           // a fault, with its reason text
  for (int k = 0; k < 200; ++k) rig.step();
  const long after = g_allocations.load();
  EXPECT_EQ(rig.controller.fault(), MagnetFault::motor_stalled) << rig.controller.reason();
  EXPECT_EQ(after - before, 0);
  // The counter works.
  auto* probe = new std::vector<int>(10);
  EXPECT_GT(g_allocations.load(), after);
  delete probe;
}
