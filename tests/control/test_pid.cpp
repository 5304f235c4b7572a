#include <cmath>

#include <gtest/gtest.h>

#include "ara/control/pid.hpp"
#include "ara/core/error.hpp"

using namespace ara::control;

namespace {
// A first-order plant y' = (u - y) / tau, stepped at dt.
struct Lag {
  double y = 0, tau = 0.1;
  double step(double u, double dt) { return y += (u - y) * dt / tau; }
};
}  // namespace

TEST(Pid, ProportionalIntegralReachesTheSetPoint) {
  Pid pid(PidGains{2.0, 5.0, 0.0});
  Lag plant;
  for (int i = 0; i < 5000; ++i) plant.step(pid.update(1.0, plant.y, 0.001), 0.001);
  EXPECT_NEAR(plant.y, 1.0, 1e-3);
  // With P alone there is the steady-state error of a proportional loop: 1 / (1 + kp).
  Pid p_only(PidGains{2.0, 0.0, 0.0});
  Lag plant2;
  for (int i = 0; i < 5000; ++i) plant2.step(p_only.update(1.0, plant2.y, 0.001), 0.001);
  EXPECT_NEAR(plant2.y, 2.0 / 3.0, 1e-3);
}

TEST(Pid, AntiWindupKeepsTheIntegralWithinTheLimits) {
  PidGains g{1.0, 10.0, 0.0, -1.0, 1.0};
  Pid pid(g);
  // The plant cannot respond for 2 s (saturated): the integral must not wind up.
  for (int i = 0; i < 2000; ++i) pid.update(5.0, 0.0, 0.001);
  EXPECT_DOUBLE_EQ(pid.output(), 1.0);
  EXPECT_LE(pid.integral(), 1.0);
  // As soon as the error reverses, the output leaves saturation (no long unwinding).
  const double u = pid.update(-1.0, 0.0, 0.001);
  EXPECT_LT(u, 1.0);
}

TEST(Pid, DerivativeOnMeasurementHasNoSetPointKickAndIsFiltered) {
  Pid pid(PidGains{0.0, 0.0, 1.0, -1e9, 1e9, 0.01});
  pid.update(0.0, 0.0, 0.001);
  EXPECT_DOUBLE_EQ(pid.update(10.0, 0.0, 0.001), 0.0);  // a set-point step: no kick
  // A measurement ramp of 1 per second: the filtered derivative tends to -kd * 1.
  double y = 0, u = 0;
  for (int i = 0; i < 1000; ++i) u = pid.update(0.0, y += 0.001, 0.001);
  EXPECT_NEAR(u, -1.0, 1e-3);
}

TEST(Pid, ManualToAutomaticAndGainChangesAreBumpless) {
  Pid pid(PidGains{2.0, 1.0, 0.0});
  for (int i = 0; i < 100; ++i) pid.update(1.0, 0.3, 0.01);
  pid.set_manual(0.7);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.3, 0.01), 0.7);
  pid.set_automatic();
  EXPECT_NEAR(pid.update(1.0, 0.3, 0.01), 0.7, 0.01);  // continues from the manual output
  const double before = pid.output();
  pid.set_gains(PidGains{8.0, 1.0, 0.0});
  EXPECT_NEAR(pid.update(1.0, 0.3, 0.01), before, 0.01);  // the integral absorbed the new P
}

TEST(Pid, BadGainsAndInputs) {
  EXPECT_THROW(Pid(PidGains{-1.0, 0, 0}), ara::core::ParameterError);
  EXPECT_THROW(Pid(PidGains{std::nan(""), 0, 0}), ara::core::ParameterError);
  EXPECT_THROW(Pid(PidGains{1, 0, 0, 1.0, -1.0}), ara::core::ParameterError);
  try {
    Pid(PidGains{1, -2, 0});
    FAIL();
  } catch (const ara::core::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("pid.ki"), std::string::npos) << e.what();
  }
  Pid pid(PidGains{1, 0, 0});
  pid.update(1, 0, 0.01);
  const double u = pid.output();
  EXPECT_DOUBLE_EQ(pid.update(std::nan(""), 0, 0.01), u);  // rejected, not propagated
  EXPECT_DOUBLE_EQ(pid.update(1, 0, 0.0), u);
  EXPECT_EQ(pid.rejected_steps(), 2);
}
