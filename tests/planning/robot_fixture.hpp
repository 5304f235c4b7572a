#pragma once
// The robot model the planning tests share, loaded once per test binary.
#include <string>

#include "ara/kinematics/robot_model.hpp"

namespace ara::test {

inline const kinematics::RobotModel& robot() {
  static const kinematics::RobotModel m = kinematics::load_robot_model(std::string(ARA_SOURCE_DIR) + "/models/ara.urdf");
  return m;
}

}  // namespace ara::test
