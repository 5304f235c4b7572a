#pragma once
// Faults the simulation can inject, and their command-line text (ara sim --fault).
#include <string>

#include "ara/control/magnet.hpp"
#include "ara/hal/hal.hpp"

namespace ara::sim {

/// A fault to inject, from `at_s` on (simulated time).
enum class FaultKind { magnet_weak, magnet_fail, wheel_slip, sensor_stuck, joint_lag };
const char* to_string(FaultKind kind);
struct Fault {
  FaultKind kind = FaultKind::magnet_weak;
  hal::Foot foot = hal::Foot::a;
  control::MagnetSide side = control::MagnetSide::left;  // sensor_stuck
  int joint = 0;              // joint_lag: 0..5
  double value = 0.5;         // magnet_weak: force scale; wheel_slip: friction scale; joint_lag: time constant (s)
  double at_s = 0.0;
};
/// "kind[:foot|:joint][:value][@time]", e.g. magnet_weak:a:0.3@2, magnet_fail:b, wheel_slip:a:0.1,
/// sensor_stuck:b:left@1, joint_lag:j3:0.3. Throws InputError naming the text.
Fault parse_fault(const std::string& text);

}  // namespace ara::sim
