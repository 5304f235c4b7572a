// C++20: the one configuration loader of apps/ara and the CNN.
#include "ara_ros/node_config.hpp"

#include <filesystem>
#include <fstream>
#include <random>

#include "ara/core/data_dir.hpp"
#include "ara/core/error.hpp"
#include "ara/inspection/segnet.hpp"
#include "config.hpp"

namespace ara::ros_bridge {

NodeConfig load_node_config(const std::string& overrides_yaml) {
  std::vector<std::string> files;
  std::filesystem::path tmp;
  if (!overrides_yaml.empty()) {
    std::random_device rd;
    tmp = std::filesystem::temp_directory_path() / ("ara_ros_params_" + std::to_string(rd()) + ".yaml");
    std::ofstream(tmp) << overrides_yaml;
    files.push_back(tmp.string());
  }
  app::Config c;
  try {
    c = app::load_config(files);
  } catch (...) {
    if (!tmp.empty()) std::filesystem::remove(tmp);
    throw;
  }
  if (!tmp.empty()) std::filesystem::remove(tmp);
  NodeConfig n;
  n.urdf_path = core::data_path("models/ara.urdf");
  n.facts_path = core::data_path("config/robot.yaml");
  n.model_path = core::data_path("models/segnet.pt");
  n.facts = core::load_robot_facts(n.facts_path);
  n.perception = c.perception;
  n.perception.set_footprint(n.facts.footprint_length, n.facts.footprint_width);
  n.perception.camera = c.camera.intrinsics;
  n.planning = c.planning;
  n.planning.footprint_length = n.facts.footprint_length;
  n.planning.footprint_width = n.facts.footprint_width;
  n.mission.mission = c.mission_params();
  n.mission.drawing = c.mission.drawing;
  n.mission.sim = c.sim_params();
  return n;
}

bench::MissionRun run_mission_with_cnn(const world::World& world, const kinematics::RobotModel& robot, const NodeConfig& config,
                                       const bench::MissionRunOptions& options) {
  const inspection::Segmenter model = inspection::Segmenter::load(config.model_path);
  return bench::run_mission(world, robot, config.facts, &model, options);
}

}  // namespace ara::ros_bridge
