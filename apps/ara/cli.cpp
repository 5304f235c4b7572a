// Shared plumbing of the `ara` programs (ara and ara-inspection).
#include <iostream>

#include <fmt/format.h>

#include "ara/core/data_dir.hpp"
#include "ara/core/error.hpp"
#include "ara/core/log.hpp"
#include "ara/core/pose.hpp"
#include "ara/core/version.hpp"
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

namespace {
std::vector<std::string> g_config_files;

// Every verb (a subcommand without subcommands of its own) takes --config.
void add_config_options(CLI::App& app) {
  const auto subs = app.get_subcommands([](const CLI::App*) { return true; });
  if (subs.empty() && app.get_parent() != nullptr) {
    add_config_option(app, g_config_files);
    return;
  }
  for (CLI::App* sub : subs) add_config_options(*sub);
}
}  // namespace

const Config& config() {
  static const Config c = load_config(g_config_files);
  return c;
}

int run_program(int argc, char** argv, const std::function<void(CLI::App&, Output&, std::function<void()>&)>& add_verbs) {
  CLI::App app{"ara: autonomy framework of the ARA steel-bridge inspection robot"};
  app.set_version_flag("--version", std::string("ara ") + core::kVersion);
  app.require_subcommand(1);
  app.fallthrough();  // --json and --log-level also after the verb: `ara render ... --json`
  Output out;
  std::string log_level = "warn";
  app.add_flag("--json", out.json, "machine-readable output on stdout");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  std::function<void()> run;
  add_verbs(app, out, run);
  add_config_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    core::init_logging(log_level);
    run();
    return 0;
  } catch (const core::InputError& e) {
    std::cerr << "ara: error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ara: internal error: " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace ara::app
