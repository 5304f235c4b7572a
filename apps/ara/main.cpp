// `ara`: the command-line program, thin over the libraries. Exit codes: 0 success, 2 bad input or
// usage, 1 internal failure.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/log.hpp"
#include "ara/core/pose.hpp"
#include "ara/core/version.hpp"
#include "cli.hpp"

namespace ara::app {

void Output::emit(const nlohmann::json& result, const std::string& human) const {
  if (json)
    std::cout << result.dump() << std::endl;
  else
    std::cerr << human << std::endl;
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

}  // namespace ara::app

int main(int argc, char** argv) {
  // libtorch's OpenMP pool (libgomp) busy-waits between parallel regions by default. With another
  // process on one of two cores that turned a 21 ms inference into 570 ms (measured). The policy is
  // read once, when libgomp loads, so ara runs itself again with it set (unless the user set it).
  if (!std::getenv("OMP_WAIT_POLICY") && setenv("OMP_WAIT_POLICY", "PASSIVE", 1) == 0) execv("/proc/self/exe", argv);
  CLI::App app{"ara: autonomy framework of the ARA steel-bridge inspection robot"};
  app.set_version_flag("--version", std::string("ara ") + ara::core::kVersion);
  app.require_subcommand(1);
  app.fallthrough();  // --json and --log-level also after the verb: `ara render ... --json`
  ara::app::Output out;
  std::string log_level = "warn";
  app.add_flag("--json", out.json, "machine-readable output on stdout");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  std::function<void()> run;
  ara::app::add_world_verb(app, out, run);
  ara::app::add_render_verb(app, out, run);
  ara::app::add_perceive_verb(app, out, run);
  ara::app::add_localize_verb(app, out, run);
  ara::app::add_control_verb(app, out, run);
  ara::app::add_fk_verb(app, out, run);
  ara::app::add_plan_jump_verb(app, out, run);
  ara::app::add_ik_verb(app, out, run);
  ara::app::add_bench_verb(app, out, run);
  ara::app::add_inspection_verbs(app, out, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    ara::core::init_logging(log_level);
    run();
    return 0;
  } catch (const ara::core::InputError& e) {
    std::cerr << "ara: error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ara: internal error: " << e.what() << std::endl;
    return 1;
  }
}
