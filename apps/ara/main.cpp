// `ara`: the command-line program, thin over the libraries. Exit codes: 0 success, 2 bad input or
// usage, 1 internal failure. The inspection verbs (libtorch) run in `ara-inspection`, next to this
// binary: loading libtorch costs about half a second, which no other verb should pay.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "cli.hpp"

namespace {
// The verb of the command line: the first argument that is neither a global flag nor its value.
std::string verb_of(int argc, char** argv, int* index) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--log-level") {
      ++i;
      continue;
    }
    if (!a.empty() && a[0] == '-') continue;
    *index = i;
    return a;
  }
  return {};
}

bool is_inspection(int argc, char** argv) {
  int i = 0;
  const std::string verb = verb_of(argc, argv, &i);
  const auto& verbs = ara::app::inspection_verbs();
  if (std::find(verbs.begin(), verbs.end(), verb) != verbs.end()) return true;
  return verb == "bench" && i + 1 < argc && std::string(argv[i + 1]) == "segment";
}
}  // namespace

int main(int argc, char** argv) {
  if (is_inspection(argc, argv)) {
    // libtorch's OpenMP pool (libgomp) busy-waits between parallel regions by default: with another
    // process on one of two cores that turned a 21 ms inference into 570 ms (measured). libgomp
    // reads the policy once, when it loads, so it is set here, before ara-inspection starts.
    setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::string inspection = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "ara-inspection";
    execv(inspection.c_str(), argv);
    std::cerr << "ara: internal error: cannot run " << inspection << " (the inspection verbs live there)" << std::endl;
    return 1;
  }
  return ara::app::run_program(argc, argv, [](CLI::App& app, ara::app::Output& out, std::function<void()>& run) {
    ara::app::add_world_verb(app, out, run);
    ara::app::add_render_verb(app, out, run);
    ara::app::add_perceive_verb(app, out, run);
    ara::app::add_localize_verb(app, out, run);
    ara::app::add_control_verb(app, out, run);
    ara::app::add_fk_verb(app, out, run);
    ara::app::add_plan_jump_verb(app, out, run);
    ara::app::add_sim_verb(app, out, run);
    ara::app::add_ik_verb(app, out, run);
    ara::app::add_bench_verb(app, out, run);
    ara::app::add_config_verb(app, out, run);
    // Listed for --help; never parsed here (main hands them to ara-inspection first).
    for (const auto& v : ara::app::inspection_verbs()) app.add_subcommand(v, "inspection: see `ara " + v + " --help`");
    app.get_subcommand("bench")->add_subcommand("segment", "inspection: see `ara bench segment --help`");
  });
}
