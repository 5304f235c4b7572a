#pragma once
// A PID controller for control loops: no allocation and no exceptions inside update().
#include <limits>
#include "ara/core/params.hpp"

namespace ara::control {

struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  double derivative_tau = 0.0;
  double setpoint_weight = 1.0;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, kp, "", "output per unit error");
    ARA_PARAM(v, ki, "", "output per unit error and second");
    ARA_PARAM(v, kd, "", "output per unit error rate (on the measurement)");
    ARA_PARAM(v, output_min, "", "");
    ARA_PARAM(v, output_max, "", "");
    ARA_PARAM(v, derivative_tau, "s", "time constant of the derivative's first-order low-pass (0: none)");
    ARA_PARAM(v, setpoint_weight, "", "b in P = kp (b r - y): below 1 softens set-point steps");
  }

  /// Throws ParameterError naming the field: gains and tau finite and >= 0, weight in [0, 1],
  /// output_min < output_max (not NaN).
  void validate() const;
};

class Pid {
 public:
  explicit Pid(const PidGains& gains = {});  // validates

  /// One step: the output for set point r and measurement y after dt seconds. The integrator is
  /// clamped so that the output stays within its limits (anti-windup); the derivative acts on the
  /// measurement (no kick on set-point changes). dt <= 0 or a non-finite input returns the last
  /// output unchanged (and counts in rejected_steps()).
  double update(double setpoint, double measurement, double dt);

  /// Manual mode: the output is `output` until set_automatic(); switching back is bumpless.
  void set_manual(double output);
  /// Back to automatic: the integrator is set so that the next output continues from the last one.
  void set_automatic();
  bool automatic() const { return automatic_; }
  /// New gains (validated; throws ParameterError); the integrator is rescaled so the output does not jump.
  void set_gains(const PidGains& gains);
  /// Clears the state; the next output starts from `output` (bumpless start).
  void reset(double output = 0.0);

  double output() const { return output_; }
  double integral() const { return integral_; }
  const PidGains& gains() const { return gains_; }
  long rejected_steps() const { return rejected_; }

 private:
  PidGains gains_;
  double integral_ = 0.0;  // the integral term itself (output units)
  double derivative_ = 0.0;
  double last_measurement_ = 0.0;
  double last_weighted_error_ = 0.0;  // b r - y of the last step
  double output_ = 0.0;
  bool have_measurement_ = false;
  bool automatic_ = true;
  long rejected_ = 0;
};

}  // namespace ara::control
