// `ara-inspection`: the inspection verbs of `ara` (libtorch), which `ara` hands over to. Run
// directly it behaves the same.
#include <unistd.h>

#include <cstdlib>

#include "cli.hpp"

int main(int argc, char** argv) {
  // See ara's main: libgomp must start with the passive wait policy.
  if (!std::getenv("OMP_WAIT_POLICY") && setenv("OMP_WAIT_POLICY", "PASSIVE", 1) == 0) execv("/proc/self/exe", argv);
  return ara::app::run_program(argc, argv, [](CLI::App& app, ara::app::Output& out, std::function<void()>& run) {
    app.add_subcommand("bench", "benchmarks")->require_subcommand(1);
    ara::app::add_inspection_verbs(app, out, run);
    ara::app::add_mission_verb(app, out, run);
  });
}
