// The firmware core on the host against known answers: quadrature counts of a known motion, the
// integer PI against the floating-point one, the magnet array in closed loop with the simulated
// plant (the host controller's figures), the wheel loop on a motor model, and the device's watchdog.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "ara/control/magnet.hpp"
#include "ara/control/pid.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/hal/serial/serial_robot.hpp"
#include "ara/sim/magnet_plant.hpp"
#include "ara_fw/device.hpp"
#include "wheel_motor.hpp"

namespace {

using namespace ara;
using fw::WireMode;

TEST(Quadrature, CountsAKnownMotionBothWays) {
  const uint8_t forward[4] = {0, 1, 3, 2};
  fw::Quadrature q;
  q.init(0);
  for (int i = 1; i <= 4 * 100; ++i) q.update(forward[i % 4]);
  EXPECT_EQ(q.count, 400);
  for (int i = 4 * 100 - 1; i >= 0; --i) q.update(forward[i % 4]);
  EXPECT_EQ(q.count, 0);
  q.update(3);  // from 0 to 3: both channels changed, a missed edge
  EXPECT_EQ(q.errors, 1);
  EXPECT_EQ(q.count, 0);
}

TEST(IntegerPi, FollowsTheFloatingPointPi) {
  const fw::PiGains g{0.3f, 0.6f, -255, 255};
  fw::Pi pi(g, 1000);
  control::Pid ref(control::PidGains{.kp = 0.3, .ki = 0.6, .output_min = -255, .output_max = 255});
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    const int error = static_cast<int>(800 * std::sin(k * 0.003)) + (k > 2500 ? 300 : 0);
    const double expected = ref.update(static_cast<double>(error), 0.0, 1.0e-3);
    worst = std::max(worst, std::abs(pi.update(error) - expected));
  }
  EXPECT_LE(worst, 1.1);  // one count of truncation, and kp rounded to Q12 (0.3 -> 1229/4096)
}

TEST(GapSensor, AdcRoundTripWithinOneCount) {
  EXPECT_EQ(fw::GapSensorCalibration{}.um_per_count_q12, 44444);  // (5000 / 1024 mV) / (0.45 mV/um) * 4096
  EXPECT_EQ(fw::GapSensorCalibration{}.offset_um_q12, 2275556);   // 250 mV / (0.45 mV/um) * 4096
  for (int um = -400; um <= 9900; um += 37) {
    const int16_t back = fw::gap_um_from_adc(fw::adc_from_gap_um(um));
    EXPECT_NEAR(back, um, 11) << um;  // 10.85 um per count
  }
  EXPECT_EQ(fw::gap_um_from_adc(0), fw::kGapInvalid);
  EXPECT_EQ(fw::gap_um_from_adc(1023), fw::kGapInvalid);
}

// The firmware's defaults are the host controller's (config/control.yaml's magnet section), in um
// and PWM counts: one set of numbers, held together here.
TEST(FirmwareMagnet, DefaultsAreTheHostControllersConfiguration) {
  const control::MagnetControlParams h;
  const fw::MagnetArrayParams f;
  const auto um = [](double m) { return static_cast<int>(std::lround(m * 1e6)); };
  EXPECT_EQ(f.period_us, std::lround(h.period_s * 1e6));
  EXPECT_EQ(f.untouched_gap_um, um(h.untouched_gap_m));
  EXPECT_EQ(f.released_gap_um, um(h.released_gap_m));
  EXPECT_EQ(f.pwm_limit, h.pwm_limit);
  EXPECT_FLOAT_EQ(f.side.kp * 1000, h.side_pid.kp);  // per um = per mm / 1000
  EXPECT_FLOAT_EQ(f.side.ki * 1000, h.side_pid.ki);
  EXPECT_EQ(f.side.output_max, h.side_pid.output_max);
  EXPECT_FLOAT_EQ(f.level.kp * 1000, h.level_pid.kp);
  EXPECT_FLOAT_EQ(f.level.ki * 1000, h.level_pid.ki);
  EXPECT_EQ(f.level.output_max, h.level_pid.output_max);
  EXPECT_EQ(f.rate_feedforward, h.rate_feedforward);
  EXPECT_EQ(f.lift_um_per_period, um(h.lift_rate_m_per_s * h.period_s));
  EXPECT_EQ(f.lower_um_per_period, um(h.lower_rate_m_per_s * h.period_s));
  EXPECT_EQ(f.filter_alpha_q8, std::lround(h.filter_alpha * 256));
  EXPECT_EQ(f.settle_band_um, um(h.settle_band_m));
  EXPECT_EQ(f.settle_samples, h.settle_samples);
  EXPECT_EQ(f.contact_zone_um, um(h.contact_zone_m));
  EXPECT_EQ(f.contact_tolerance_um, um(h.contact_tolerance_m));
  EXPECT_EQ(f.contact_confirm_samples, h.contact_confirm_samples);
  EXPECT_EQ(f.press_pwm, h.press_pwm);
  EXPECT_EQ(f.hold_pwm, h.hold_pwm);
  EXPECT_EQ(f.valid_min_um, um(h.valid_min_m));
  EXPECT_EQ(f.valid_max_um, um(h.valid_max_m));
  EXPECT_EQ(f.out_of_range_samples, h.out_of_range_samples);
  EXPECT_EQ(f.stuck_samples, h.stuck_samples);
  EXPECT_EQ(f.disagree_tolerance_um, um(h.disagree_tolerance_m));
  EXPECT_EQ(f.disagree_samples, h.disagree_samples);
  EXPECT_EQ(f.disagree_hover_samples, h.disagree_hover_samples);
  EXPECT_EQ(f.stall_pwm, h.stall_pwm);
  EXPECT_EQ(f.stall_samples, h.stall_samples);
  EXPECT_EQ(f.stall_motion_um, um(h.stall_motion_m));
}

// The firmware's array on the simulated plant, its readings through the ADC's quantisation.
struct MagnetLoop {
  sim::MagnetArrayPlant plant;
  fw::MagnetArray array;
  explicit MagnetLoop(double gap_m, WireMode at, std::uint64_t seed = 3)
      : plant(sim::MagnetPlantParams{}, seed, gap_m, gap_m) {
    array.reset(at);
  }
  static int16_t reading(double gap_m) {
    return std::isfinite(gap_m) ? fw::gap_um_from_adc(fw::adc_from_gap_um(std::lround(gap_m * 1e6))) : fw::kGapInvalid;
  }
  void step() {
    const control::MagnetMeasurement m = plant.read_sensors();
    const fw::MagnetPwm u = array.update(reading(m.gap_left_m), reading(m.gap_right_m));
    plant.step(u.left, u.right, 1.0e-3);
  }
  double gap_mm(control::MagnetSide s) const { return plant.gap_m(s) * 1e3; }
};

TEST(FirmwareMagnet, TouchedToUntouchedSettlesLikeTheHostController) {
  MagnetLoop loop(0.0, WireMode::touched);
  loop.array.set_target(WireMode::untouched);
  double settle_s = -1;
  for (int k = 1; k <= 1000; ++k) {
    loop.step();
    const bool in = std::abs(loop.gap_mm(control::MagnetSide::left) - 1.0) <= 0.1 &&
                    std::abs(loop.gap_mm(control::MagnetSide::right) - 1.0) <= 0.1;
    if (!in) settle_s = -1;
    else if (settle_s < 0) settle_s = k * 1e-3;
  }
  const sim::MagnetRunResult host = sim::simulate_transition(control::MagnetMode::touched, control::MagnetMode::untouched, 1.0, 3);
  std::printf("[core] touched -> untouched settled +-0.1 mm in %.3f s (host controller %.3f s)\n", settle_s, host.settle_s);
  ASSERT_GT(settle_s, 0);
  EXPECT_LE(settle_s, host.settle_s * 1.05) << "host " << host.settle_s;  // the same control law, in integers
  EXPECT_EQ(loop.array.status(), fw::ArrayStatus::untouched);
  EXPECT_LT(std::abs(loop.gap_mm(control::MagnetSide::left) - loop.gap_mm(control::MagnetSide::right)), 0.1);
}

TEST(FirmwareMagnet, UntouchedToTouchedConfirmsContactOnBothSensors) {
  MagnetLoop loop(1.0e-3, WireMode::untouched);
  for (int k = 0; k < 300; ++k) loop.step();  // settle first
  loop.array.set_target(WireMode::touched);
  int confirmed_ms = -1;
  for (int k = 1; k <= 1000 && confirmed_ms < 0; ++k) {
    loop.step();
    if (loop.array.status() == fw::ArrayStatus::touched) confirmed_ms = k;
  }
  const sim::MagnetRunResult host = sim::simulate_transition(control::MagnetMode::untouched, control::MagnetMode::touched, 1.0, 3);
  std::printf("[core] untouched -> touched confirmed in %.3f s (host controller %.3f s)\n", confirmed_ms * 1e-3, host.touch_s);
  ASSERT_GT(confirmed_ms, 0);
  EXPECT_LE(confirmed_ms * 1e-3, host.touch_s * 1.05) << "host " << host.touch_s;
  EXPECT_LT(loop.gap_mm(control::MagnetSide::left), 0.01);
  EXPECT_LT(loop.gap_mm(control::MagnetSide::right), 0.01);
}

TEST(FirmwareMagnet, ReleasedLiftsAndHoldsWithoutDrive) {
  MagnetLoop loop(1.0e-3, WireMode::untouched);
  for (int k = 0; k < 300; ++k) loop.step();
  loop.array.set_target(WireMode::released);
  for (int k = 0; k < 2000; ++k) loop.step();
  EXPECT_EQ(loop.array.status(), fw::ArrayStatus::released);
  EXPECT_NEAR(loop.gap_mm(control::MagnetSide::left), 6.0, 0.1);
}

// As the host controller's MagnetFaults.NoStallFromReadingsOfAnEarlierPhase: released, the foot
// moves 0.15 mm off the steel, then touched; the stall check must judge the descent by its own
// readings, not by a running mean carried over from the lift.
TEST(FirmwareMagnet, NoStallFromReadingsOfAnEarlierPhase) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    MagnetLoop loop(1.0e-3, WireMode::untouched, seed);
    fw::MagnetArrayParams fp;
    fp.stall_pwm = 120;  // the mission's descent commanded full drive from its first sample
    loop.array = fw::MagnetArray(fp);
    loop.array.reset(WireMode::untouched);
    for (int k = 0; k < 300; ++k) loop.step();
    loop.array.set_target(WireMode::released);
    for (int k = 0; k < 2000; ++k) loop.step();
    ASSERT_EQ(loop.array.status(), fw::ArrayStatus::released);
    for (const auto side : {control::MagnetSide::left, control::MagnetSide::right}) loop.plant.set_steel_distance(side, 0.15e-3);
    for (int k = 0; k < 100; ++k) loop.step();
    loop.array.set_target(WireMode::touched);
    for (int k = 0; k < 2000 && loop.array.status() == fw::ArrayStatus::moving; ++k) {
      loop.step();
      if (loop.gap_mm(control::MagnetSide::left) < 1.0)
        for (const auto side : {control::MagnetSide::left, control::MagnetSide::right}) loop.plant.set_steel_distance(side, 0.0);
    }
    EXPECT_EQ(loop.array.status(), fw::ArrayStatus::touched);
    EXPECT_EQ(loop.array.fault(), fw::ArrayFault::none);
  }
}

struct FaultCase {
  sim::MagnetSensorFault sensor;
  bool stall;
  fw::ArrayFault expected;
};

class FirmwareMagnetFaults : public ::testing::TestWithParam<FaultCase> {};

// As the host controller's MagnetFaults.EachFaultIsFoundWithin50msAndTheArrayHeld: a stuck or
// out-of-range sensor while hovering, a bias while touching down (hovering, the levelling removes
// it like a rocking foot's tilt), a stall while lifting; the stall within 100 ms, the rest within 50.
TEST_P(FirmwareMagnetFaults, DetectedWithin50msAndHeld) {
  const FaultCase c = GetParam();
  MagnetLoop loop(c.stall ? 0.0 : 1.0e-3, c.stall ? WireMode::touched : WireMode::untouched);
  for (int k = 0; k < 300 && !c.stall; ++k) loop.step();
  ASSERT_NE(loop.array.status(), fw::ArrayStatus::fault);
  if (c.stall) {
    loop.plant.set_motor_stalled(control::MagnetSide::left, true);
    loop.array.set_target(WireMode::untouched);
  } else if (c.sensor == sim::MagnetSensorFault::bias) {
    loop.array.set_target(WireMode::touched);
    for (int k = 0; k < 20; ++k) loop.step();
    loop.plant.set_sensor_fault(control::MagnetSide::right, c.sensor, 0.5e-3);
  } else {
    loop.plant.set_sensor_fault(control::MagnetSide::right, c.sensor, 0.5e-3);
  }
  int detected_ms = -1;
  double at_detection = 0;
  for (int k = 1; k <= 300; ++k) {
    loop.step();
    if (detected_ms < 0 && loop.array.status() == fw::ArrayStatus::fault) {
      detected_ms = k;
      at_detection = loop.gap_mm(control::MagnetSide::right);
    }
  }
  std::printf("[core] %s detected in %d ms\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(), detected_ms);
  ASSERT_GT(detected_ms, 0);
  EXPECT_LE(detected_ms, 50);
  EXPECT_EQ(loop.array.fault(), c.expected);
  EXPECT_NEAR(loop.gap_mm(control::MagnetSide::right), at_detection, 0.05);  // held where it was
  EXPECT_EQ(loop.array.update(500, 500).left, 0);
}

INSTANTIATE_TEST_SUITE_P(Faults, FirmwareMagnetFaults,
                         ::testing::Values(FaultCase{sim::MagnetSensorFault::stuck, false, fw::ArrayFault::sensor_stuck},
                                           FaultCase{sim::MagnetSensorFault::out_of_range, false, fw::ArrayFault::sensor_out_of_range},
                                           FaultCase{sim::MagnetSensorFault::bias, false, fw::ArrayFault::sensor_disagree},
                                           FaultCase{sim::MagnetSensorFault::none, true, fw::ArrayFault::motor_stalled}));

TEST(FirmwareWheel, TracksAStepWithin5PercentIn300ms) {
  for (double gain : {0.8, 1.0, 1.25}) {  // the feedforward off by -20 % .. +25 %
    fw::WheelLoop loop{fw::WheelParams{}};
    test::WheelMotor m{gain};
    loop.set_target(3000);  // 3 rad/s
    double at_300 = 0, mean_late = 0;
    int n_late = 0;
    for (int k = 0; k < 100; ++k) {  // 1 s of 10 ms periods
      const int16_t u = loop.update(static_cast<int32_t>(m.ticks()));
      for (int j = 0; j < 10; ++j) m.step(u, 1e-3);
      if (k == 30) at_300 = m.speed;
      if (k >= 50) {
        mean_late += m.speed;
        ++n_late;
      }
    }
    EXPECT_NEAR(at_300, 3.0, 0.15) << "gain " << gain;
    EXPECT_NEAR(mean_late / n_late, 3.0, 0.03) << "gain " << gain;
  }
}

// The whole device, bytes in and out.
struct Host {
  fw::Device device;
  fw::DeviceInputs in;
  fw::DeviceOutputs out;
  uint16_t seq = 1;
  uint32_t noise = 1;
  std::vector<fw::TelemetryMsg> telemetry;
  fw::FrameReceiver rx;
  void send(const fw::CommandMsg& c) {
    uint8_t payload[fw::kMaxPayload], wire[fw::kMaxEncoded];
    fw::write(c, payload);
    const size_t n = fw::encode_frame(fw::MsgType::command, seq++, payload, fw::kCommandSize, wire, sizeof wire);
    for (size_t i = 0; i < n; ++i) device.receive(wire[i]);
  }
  void tick() {
    ++in.now_ms;
    // Live sensors near 1 mm: their noise (+-30 um) moves the readings by a few ADC counts.
    for (int i = 0; i < fw::kSensors; ++i) {
      noise = noise * 1103515245u + 12345u;
      in.adc[i] = fw::adc_from_gap_um(1000 + static_cast<int32_t>((noise >> 16) % 61) - 30);
    }
    device.tick(in, out);
    uint8_t wire[fw::kMaxEncoded];
    for (size_t n; (n = device.pending_frame(wire, sizeof wire)) > 0;)
      for (size_t i = 0; i < n; ++i)
        if (rx.push(wire[i]) && rx.frame().type == static_cast<uint8_t>(fw::MsgType::telemetry)) {
          fw::TelemetryMsg t;
          fw::read(rx.frame().payload, t);
          telemetry.push_back(t);
        }
  }
};

TEST(FirmwareDevice, WatchdogStopsWheelsAndTouchesMagnetsWithin100ms) {
  Host h;
  EXPECT_TRUE(h.device.watchdog_tripped());  // power-up: no host yet
  EXPECT_EQ(h.device.array(0).target(), WireMode::touched);
  fw::CommandMsg c;
  c.wheel_mrad_s[0] = 2000;
  c.magnet_mode[0] = c.magnet_mode[1] = static_cast<uint8_t>(WireMode::untouched);
  for (int k = 0; k < 200; ++k) {
    if (k % 20 == 0) h.send(c);  // 50 Hz
    h.tick();
  }
  EXPECT_FALSE(h.device.watchdog_tripped());
  EXPECT_EQ(h.device.array(1).target(), WireMode::untouched);
  EXPECT_EQ(h.device.wheel(0).target(), 2000);
  const uint32_t last_command = h.in.now_ms - 19;
  int tripped_at = -1;
  for (int k = 0; k < 300 && tripped_at < 0; ++k) {
    h.tick();
    if (h.device.watchdog_tripped()) tripped_at = static_cast<int>(h.in.now_ms - last_command);
  }
  EXPECT_GE(tripped_at, 100);
  EXPECT_LE(tripped_at, 102);
  EXPECT_EQ(h.device.wheel(0).target(), 0);
  for (int i = 0; i < fw::kWheels; ++i) EXPECT_EQ(h.out.wheel_pwm[i], 0);
  EXPECT_EQ(h.device.array(0).target(), WireMode::touched);
  EXPECT_EQ(h.device.array(1).target(), WireMode::touched);
  EXPECT_EQ(h.device.watchdog_trips(), 1);
  for (int k = 0; k < 20; ++k) h.tick();
  ASSERT_FALSE(h.telemetry.empty());
  EXPECT_TRUE(h.telemetry.back().flags & fw::kWatchdogTripped);
  // The host comes back with a fresh session (seq from 1): accepted after the trip.
  h.seq = 1;
  h.send(c);
  h.tick();
  EXPECT_FALSE(h.device.watchdog_tripped());
}

TEST(FirmwareDevice, AnImpossibleModeIsNotActedOn) {
  Host h;
  fw::CommandMsg c;
  c.wheel_mrad_s[2] = 1000;
  c.magnet_mode[0] = 7;
  h.send(c);
  h.tick();
  EXPECT_EQ(h.device.wheel(2).target(), 0);
  EXPECT_TRUE(h.device.watchdog_tripped());
  EXPECT_EQ(h.device.link().bad_value, 1);
  EXPECT_EQ(h.device.link().bad_length, 0);
}

TEST(FirmwareDevice, TelemetryAt100HzAndCountersEvery10th) {
  Host h;
  for (int k = 0; k < 1000; ++k) h.tick();
  ASSERT_EQ(h.telemetry.size(), 100u);
  for (size_t i = 1; i < h.telemetry.size(); ++i) EXPECT_EQ(h.telemetry[i].time_ms - h.telemetry[i - 1].time_ms, 10u);
  EXPECT_NEAR(h.telemetry.back().gap_um[0], 1000, 41);
}

}  // namespace
