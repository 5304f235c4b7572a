#pragma once
// Shared plumbing of the `ara` verbs: each verb registers itself on the CLI11 app and runs a handler
// that prints JSON on stdout (with --json) or a human summary on stderr.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "ara/world/world.hpp"
#include "config.hpp"

namespace ara::app {

struct Output {
  bool json = false;
  /// Prints `result` as one JSON line on stdout when --json (with "status": "ok" unless it has a
  /// status of its own), otherwise `human` on stderr.
  void emit(const nlohmann::json& result, const std::string& human) const;
};

/// Registers the verbs; each sets `run` to its handler when selected.
void add_render_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_bench_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_perceive_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_ik_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_fk_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_localize_verb(CLI::App& app, Output& out, std::function<void()>& run);  // after perceive (uses `eval`)
void add_control_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_plan_jump_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_world_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_sim_verb(CLI::App& app, Output& out, std::function<void()>& run);
void add_inspection_verbs(CLI::App& app, Output& out, std::function<void()>& run);
void add_mission_verb(CLI::App& app, Output& out, std::function<void()>& run);  // in ara-inspection: it runs the CNN
void add_config_verb(CLI::App& app, Output& out, std::function<void()>& run);
/// --threads for the verbs that run the CNN (0: one per hardware thread).
void add_threads_option(CLI::App& cmd, int& threads);  // after `bench` (adds `bench segment`)
/// The verbs that ara-inspection runs (besides `bench segment`).
const std::vector<std::string>& inspection_verbs();

/// The configuration of this run: the shipped config/*.yaml, then the files of `--config` (which
/// run_program gives every verb), loaded and validated on the first call.
const Config& config();

/// The programs' main: global flags, the verbs `add_verbs` registers, parsing and exit codes.
int run_program(int argc, char** argv, const std::function<void(CLI::App&, Output&, std::function<void()>&)>& add_verbs);

/// A pose as the 7 numbers `x y z qx qy qz qw` the options take, for JSON.
std::vector<double> pose_json(const Eigen::Isometry3d& pose);

/// The shipped data files that options default to, relative to the data directory (core::data_path).
inline constexpr const char* kRobotModel = "models/ara.urdf";
inline constexpr const char* kRobotFacts = "config/robot.yaml";
inline constexpr const char* kSegModel = "models/segnet.pt";

/// A data-file option (`--urdf`, `--robot`, `--model`): the path the user gave, relative to the working
/// directory as usual, or else the shipped file `name`, found from the program, not the working directory.
struct DataFile {
  explicit DataFile(std::string shipped) : name(std::move(shipped)) {}
  std::string name;   // the shipped default, e.g. kRobotModel
  std::string given;  // the option's value; empty when not given
  /// `given`, or core::data_path(name) (throws InputError naming every place looked).
  std::string path() const;
};

/// Adds `--NAME FILE` that fills `file.given`; the help names the shipped default.
CLI::Option* add_data_option(CLI::App& app, const std::string& name, DataFile& file, const std::string& help);

/// Adds a `--NAME x y z qx qy qz qw` option that fills `values`.
CLI::Option* add_pose_option(CLI::App& app, const std::string& name, std::vector<double>& values,
                             const std::string& help);

/// The camera pose a verb was given: `--camera` (7 numbers) or `--view` (a name in the world file);
/// throws InputError naming `verb` when neither is given.
Eigen::Isometry3d camera_pose(const world::World& world, const std::vector<double>& camera, const std::string& view,
                              const std::string& verb);

}  // namespace ara::app
