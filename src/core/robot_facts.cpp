#include "ara/core/robot_facts.hpp"

#include <fmt/format.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
#include "ara/core/params.hpp"
#include "ara/core/validate.hpp"

namespace ara::core {

double RobotFacts::magnet_force_n(double gap_m) const {
  const double s = 1.0 + std::max(0.0, gap_m) / magnets.gap_scale_m;
  return magnets.force_contact_n / (s * s);
}

void RobotFacts::validate() const {
  require_positive("robot.foot_footprint[0] (length)", footprint_length);
  require_positive("robot.foot_footprint[1] (width)", footprint_width);
  for (int i = 0; i < 3; ++i) require_positive(fmt::format("robot.foot_body[{}]", i), foot_body[i]);
  require_positive("robot.wheels.radius", wheels.radius);
  require_positive("robot.wheels.track", wheels.track);
  require_positive("robot.wheels.max_speed", wheels.max_speed);
  require_positive("robot.wheels.encoder_ticks", wheels.encoder_ticks);
  require_positive("robot.wheels.stall_torque", wheels.stall_torque);
  require_positive("robot.wheels.friction", wheels.friction);
  require_positive("robot.magnets.length", magnets.length);
  require_positive("robot.magnets.width", magnets.width);
  require_positive("robot.magnets.force_contact_n", magnets.force_contact_n);
  require_positive("robot.magnets.gap_scale_m", magnets.gap_scale_m);
  require_positive("robot.magnets.released_gap_m", magnets.released_gap_m);
  require_positive("robot.magnets.friction", magnets.friction);
  require_positive("robot.masses.foot_kg", masses.foot_kg);
  require_positive("robot.masses.link_kg", masses.link_kg);
  require_non_negative("robot.masses.camera_kg", masses.camera_kg);
  if (magnets.length > foot_body.x() || magnets.width > foot_body.y())
    throw ParameterError(fmt::format("robot.magnets ({} x {} m) must fit under robot.foot_body ({} x {} m)", magnets.length,
                                     magnets.width, foot_body.x(), foot_body.y()));
  if (2 * wheels.radius >= foot_body.z())
    throw ParameterError(fmt::format("robot.wheels.radius ({} m) must leave the wheels within robot.foot_body's height ({} m)",
                                     wheels.radius, foot_body.z()));
}

RobotFacts parse_robot_facts(const std::string& yaml, const std::string& source) {
  const YamlMap root = YamlMap::parse(yaml, source);
  const YamlMap robot = root.map("robot");
  // Required: the camera mount and the footprint (asked first, so that their absence is named).
  robot.map("camera_mount");
  robot.get<Eigen::Vector2d>("foot_footprint");
  RobotFacts f;
  read_params(robot, f);
  root.finish();
  try {
    f.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(fmt::format("{}: {}", source, e.what()));
  }
  return f;
}

RobotFacts load_robot_facts(const std::string& path) { return parse_robot_facts(read_text_file(path), path); }

}  // namespace ara::core
