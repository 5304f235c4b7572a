// The `ara` programs' main (ara and ara-inspection): global flags, --config on every verb, parsing and
// exit codes. Apart from cli.cpp so that what links the small helpers there (the fuzz targets) does
// not link every module through the configuration.
#include <iostream>

#include "ara/core/error.hpp"
#include "ara/core/log.hpp"
#include "ara/core/version.hpp"
#include "cli.hpp"

namespace ara::app {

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
