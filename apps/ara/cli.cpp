// Shared plumbing of the `ara` programs (ara and ara-inspection).
#include <iostream>

#include <fmt/format.h>

#include "ara/core/data_dir.hpp"
#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "cli.hpp"

namespace ara::app {

void Output::emit(const nlohmann::json& result, const std::string& human) const {
  if (json && result.is_object() && !result.contains("status")) {
    // A verb without outcomes of its own (render, world, fk, the benchmarks) reports that it ran.
    nlohmann::json with = result;
    with["status"] = "ok";
    std::cout << with.dump() << std::endl;
  } else if (json)
    std::cout << result.dump() << std::endl;
  else
    std::cerr << human << std::endl;
}

std::vector<double> pose_json(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix<double, 7, 1> v = core::to_7(pose);
  return {v.data(), v.data() + 7};
}

std::string DataFile::path() const { return given.empty() ? core::data_path(name) : given; }

CLI::Option* add_data_option(CLI::App& app, const std::string& name, DataFile& file, const std::string& help) {
  return app.add_option(name, file.given, help + " (default: the shipped " + file.name + ")")->type_name("FILE");
}

CLI::Option* add_pose_option(CLI::App& app, const std::string& name, std::vector<double>& values,
                             const std::string& help) {
  return app.add_option(name, values, help)->expected(7)->type_name("X Y Z QX QY QZ QW");
}

Eigen::Isometry3d camera_pose(const world::World& world, const std::vector<double>& camera, const std::string& view,
                              const std::string& verb) {
  if (!camera.empty()) return core::pose_from_7(camera);
  if (!view.empty()) return world.view(view).T_world_camera;
  throw core::InputError(verb + ": give --camera X Y Z QX QY QZ QW or --view NAME");
}

const std::vector<std::string>& inspection_verbs() {
  static const std::vector<std::string> verbs = {"make-seg-data", "train", "eval-seg", "segment", "defect-map", "mission"};
  return verbs;
}

}  // namespace ara::app
