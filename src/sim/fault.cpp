#include "ara/sim/fault.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "ara/core/error.hpp"

namespace ara::sim {

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::magnet_weak: return "magnet_weak";
    case FaultKind::magnet_fail: return "magnet_fail";
    case FaultKind::wheel_slip: return "wheel_slip";
    case FaultKind::sensor_stuck: return "sensor_stuck";
    case FaultKind::joint_lag: return "joint_lag";
  }
  return "?";
}

Fault parse_fault(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return core::InputError(fmt::format("--fault '{}': {} (kind[:foot|:joint][:value][@time], kinds magnet_weak, magnet_fail, "
                                        "wheel_slip, sensor_stuck, joint_lag)",
                                        text, why));
  };
  std::string body = text;
  Fault f;
  if (const auto at = body.find('@'); at != std::string::npos) {
    try {
      std::size_t used = 0;
      f.at_s = std::stod(body.substr(at + 1), &used);
      if (used != body.size() - at - 1 || !std::isfinite(f.at_s) || f.at_s < 0) throw bad("the time after @ is not a time >= 0 s");
    } catch (const std::logic_error&) {
      throw bad("the time after @ is not a number");
    }
    body = body.substr(0, at);
  }
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto colon = body.find(':', start);
    parts.push_back(body.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  const std::string& kind = parts[0];
  auto number = [&](const std::string& s) {
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      if (used != s.size() || !std::isfinite(v)) throw bad(fmt::format("'{}' is not a number", s));
      return v;
    } catch (const std::logic_error&) {
      throw bad(fmt::format("'{}' is not a number", s));
    }
  };
  auto foot = [&](std::size_t i) {
    if (parts.size() <= i) throw bad("the foot (a or b) is missing");
    if (parts[i] == "a") return hal::Foot::a;
    if (parts[i] == "b") return hal::Foot::b;
    throw bad(fmt::format("'{}' is not a foot (a or b)", parts[i]));
  };
  if (kind == "magnet_weak" || kind == "magnet_fail" || kind == "wheel_slip") {
    f.kind = kind == "magnet_weak" ? FaultKind::magnet_weak : kind == "magnet_fail" ? FaultKind::magnet_fail : FaultKind::wheel_slip;
    f.foot = foot(1);
    f.value = f.kind == FaultKind::magnet_fail ? 0.0 : f.kind == FaultKind::magnet_weak ? 0.3 : 0.1;
    if (parts.size() > 2 && f.kind != FaultKind::magnet_fail) f.value = number(parts[2]);
    if (parts.size() > (f.kind == FaultKind::magnet_fail ? 2u : 3u)) throw bad("too many fields");
    if (f.value < 0 || f.value > 1) throw bad(fmt::format("the scale {} is outside [0, 1]", f.value));
  } else if (kind == "sensor_stuck") {
    f.kind = FaultKind::sensor_stuck;
    f.foot = foot(1);
    if (parts.size() != 3 || (parts[2] != "left" && parts[2] != "right")) throw bad("give the side: sensor_stuck:FOOT:left|right");
    f.side = parts[2] == "left" ? control::MagnetSide::left : control::MagnetSide::right;
  } else if (kind == "joint_lag") {
    f.kind = FaultKind::joint_lag;
    if (parts.size() < 2 || parts[1].size() != 2 || parts[1][0] != 'j' || parts[1][1] < '1' || parts[1][1] > '6')
      throw bad("give the joint: joint_lag:j1..j6[:seconds]");
    f.joint = parts[1][1] - '1';
    f.value = parts.size() > 2 ? number(parts[2]) : 0.3;
    if (parts.size() > 3) throw bad("too many fields");
    if (!(f.value > 0)) throw bad("the lag's time constant must be > 0 s");
  } else {
    throw bad(fmt::format("unknown kind '{}'", kind));
  }
  return f;
}

}  // namespace ara::sim
