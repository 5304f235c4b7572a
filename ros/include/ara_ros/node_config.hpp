#pragma once
// The nodes' parameters: ara's one configuration loader (apps/ara/config.hpp, C++20) behind a
// header that compiles as C++17. The shipped config/*.yaml come first, then the ROS parameter
// server's /ara namespace written as YAML (the launch file loads the same files there), so a node
// and `ara` read the same values and reject the same mistakes.
#include <string>

#include "ara/core/robot_facts.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "ara/perception/switching.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/world/world.hpp"
#include "mission_run.hpp"

namespace ara::ros_bridge {

struct NodeConfig {
  std::string urdf_path, facts_path, model_path;  // the shipped data (core::data_path)
  core::RobotFacts facts;
  perception::SwitchingParams perception;   // footprint and camera set from the facts and camera section
  planning::JumpExecutionParams planning;   // footprint set
  bench::MissionRunOptions mission;         // mission, drawing and sim sections
};

/// Throws InputError naming the key, like `ara --config` (overrides_yaml empty: the shipped files).
NodeConfig load_node_config(const std::string& overrides_yaml);

/// One mission on `world` with the shipped CNN (`ara mission`'s run).
bench::MissionRun run_mission_with_cnn(const world::World& world, const kinematics::RobotModel& robot, const NodeConfig& config,
                                       const bench::MissionRunOptions& options);

}  // namespace ara::ros_bridge
