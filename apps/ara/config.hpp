#pragma once
// The robot's configuration, every module's parameters in one place: `ara config print` lists them,
// the shipped config/<section>.yaml files hold them, and every verb's `--config FILE` overrides any of
// them (a file with any of the sections below; later files win). The robot's facts stay in
// config/robot.yaml (`--robot`), read by core::load_robot_facts.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ara/control/coverage.hpp"
#include "ara/control/magnet.hpp"
#include "ara/control/mobile.hpp"
#include "ara/core/params.hpp"
#include "ara/inspection/train.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/localization/marker_localizer.hpp"
#include "ara/mission/drawing.hpp"
#include "ara/mission/executive.hpp"
#include "ara/perception/switching.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/sim/simulation.hpp"
#include "ara/world/rgbd_camera.hpp"

namespace ara::app {

struct ControlConfig {
  control::MagnetControlParams magnet;
  control::DriveParams drive;
  control::TrackingParams tracking;
  control::CoverageParams coverage;
  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, magnet, "", "magnet-array distance control (the microcontroller's)");
    ARA_PARAM(v, drive, "", "the wheels' drive and odometry (wheel sizes: robot.yaml)");
    ARA_PARAM(v, tracking, "", "trajectory tracking (Eq. 5-6, the mixed PID, Kanayama)");
    ARA_PARAM(v, coverage, "", "coverage lanes");
  }
};

struct KinematicsConfig {
  kinematics::IkParams ik;
  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, ik, "", "inverse kinematics");
  }
};

struct MissionConfig {
  mission::MissionParams executive;  // its own fields; perception, drive, tracking, jump and localizer come from their sections
  mission::DrawingParams drawing;
  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, executive, "", "the mission's executive");
    ARA_PARAM(v, drawing, "", "the structure's drawing");
  }
};

struct InspectionConfig {
  inspection::TrainParams train;
  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, train, "", "training the encoder-decoder CNN");
  }
};

/// Every section, in the order `ara config print` lists them. A field that another file owns is not
/// here: the robot's facts (robot.yaml: wheels, footprint, magnets) are set from --robot by the verbs.
struct Config {
  perception::SwitchingParams perception;
  ControlConfig control;
  KinematicsConfig kinematics;
  planning::JumpExecutionParams planning;
  localization::LocalizerParams localization;
  InspectionConfig inspection;
  MissionConfig mission;
  sim::SimParams sim;   // its magnet_control is control.magnet, its camera is camera
  world::CameraModel camera;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, perception, "", "switching control's perception (Sec. III-A)");
    ARA_PARAM(v, control, "", "magnet arrays, wheels, tracking, coverage (Sec. III-B, III-C)");
    ARA_PARAM(v, kinematics, "", "the arm's kinematics (Sec. III-D)");
    ARA_PARAM(v, planning, "", "the jump: landing choice, RRT-Connect, the sequence (Sec. III-D)");
    ARA_PARAM(v, localization, "", "ArUco markers");
    ARA_PARAM(v, inspection, "", "the CNN's training");
    ARA_PARAM(v, mission, "", "the autonomous mission (Fig. 1)");
    ARA_PARAM(v, sim, "", "the simulated robot (MuJoCo)");
    ARA_PARAM(v, camera, "", "the simulated RGB-D camera (ASUS Xtion Pro Live)");
  }

  /// The sections' names, in order.
  static const std::vector<std::string>& sections();
  /// Throws ParameterError naming the section and field (mission and inspection are validated where
  /// they are used: their libraries are not in every program).
  void validate() const;
  /// The mission's parameters from the sections they come from.
  mission::MissionParams mission_params() const;
  /// The simulation's parameters (its magnet control and camera from their sections).
  sim::SimParams sim_params() const;
};

/// The shipped config/<section>.yaml of every section found (core::data_path), then `files` in order:
/// each a mapping of sections, every key optional and strict (unknown keys, wrong types: InputError
/// with the file, line and key). Validated.
Config load_config(const std::vector<std::string>& files);

/// `section` of `config` as YAML, the way the shipped config/<section>.yaml is written.
std::string config_yaml(const Config& config, const std::string& section);

/// Adds `--config FILE` (repeatable) to `cmd`.
void add_config_option(CLI::App& cmd, std::vector<std::string>& files);

}  // namespace ara::app
