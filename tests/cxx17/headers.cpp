// Compiled as C++17 with -Wpedantic -Werror (tests/CMakeLists.txt): the core's headers that the ROS
// adapters (ros/, C++17 because ROS 1's headers are) include.
#include "ara/core/cloud.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/hal/hal.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "ara/mission/executive.hpp"
#include "ara/perception/switching.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/sim/scene.hpp"
#include "ara/sim/simulation.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "ara/world/world.hpp"
#include "mission_run.hpp"
