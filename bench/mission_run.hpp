#pragma once
// `ara mission`: the executive (ara::mission) on the MuJoCo robot in a world, and its evaluation
// against the truth that only the simulation knows: falls, localisation error, each member's
// coverage and defect-map IoU. The executive sees the hal and a drawing of the world offset by an
// as-built error; this file is the only place that holds both.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "ara/core/robot_facts.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "ara/mission/drawing.hpp"
#include "ara/mission/executive.hpp"
#include "ara/sim/fault.hpp"
#include "ara/sim/simulation.hpp"
#include "ara/world/world.hpp"

namespace ara::inspection {
class Segmenter;
}

namespace ara::bench {

/// One moment of a running mission, for a watcher (ROS topics, a bag): what the executive believes,
/// what the arrays' controllers report, and the truth that only the simulation knows.
struct MissionTick {
  double t = 0;                                                           // s, robot time
  mission::Mode mode = mission::Mode::start;
  Eigen::Isometry3d T_world_a_estimate = Eigen::Isometry3d::Identity();  // the executive's belief
  Eigen::Isometry3d T_world_a_true = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_b_true = Eigen::Isometry3d::Identity();
  kinematics::JointVector q = kinematics::JointVector::Zero();           // the joint encoders (hal)
  std::array<hal::MagnetReading, 2> magnets;                              // feet a, b (hal)
  std::array<hal::WheelTicks, 2> wheels;                                  // feet a, b (hal)
  int wheel_ticks_per_revolution = 1;
};

/// Watches a mission as it runs, on the mission's thread (it must not command the robot): a tick at
/// MissionRunOptions::watch_rate_hz of robot time, every camera frame the executive takes, and every
/// event of the executive's log.
class MissionWatcher {
 public:
  virtual ~MissionWatcher() = default;
  virtual void tick(const MissionTick& tick) = 0;
  virtual void frame(const hal::DepthFrame& frame, const Eigen::Isometry3d& T_world_a_estimate) = 0;
  virtual void event(const mission::MissionEvent& event) = 0;
};

struct MissionRunOptions {
  std::optional<Eigen::Vector3d> start;  // x, y (world) and yaw (rad) of foot A; none: the world file's first level member, at its end
  std::optional<std::string> goal;
  std::uint64_t seed = 1;
  std::vector<sim::Fault> faults;
  double as_built_m = 0.005;     // m, each member of the drawing is off the built one by up to this
  double as_built_deg = 0.3;     // deg, and turned by up to this
  double start_error_m = 0.005;  // m, the operator's placement error given to the executive
  double start_error_deg = 0.5;  // deg
  double sample_rate_hz = 20;    // of the recorded truth
  std::string out_dir;           // report.json and pictures; empty: none written
  MissionWatcher* watcher = nullptr;  // not owned; none: nobody watches
  double watch_rate_hz = 50;     // of robot time, the watcher's ticks
  bool progress = false;         // a progress line on stderr
  // The parameters (`ara mission` takes them from its configuration). Those that are robot facts
  // (wheels, footprint, foot body) are set from the RobotFacts, the seed from `seed`.
  mission::MissionParams mission;
  mission::DrawingParams drawing;
  sim::SimParams sim;
};

struct MissionSample {
  double t = 0;
  int mode = 0;  // mission::Mode
  Eigen::Vector3d foot_a = Eigen::Vector3d::Zero(), foot_b = Eigen::Vector3d::Zero(), estimate = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_world_a = Eigen::Isometry3d::Identity();  // true, with the arm's true angles: the robot as drawn
  kinematics::JointVector q = kinematics::JointVector::Zero();
  double gap_a_mm = 0, gap_b_mm = 0, localization_error_mm = -1;  // -1: not scored (a jump under way)
};

struct MissionRun {
  nlohmann::json report;              // what report.json holds
  std::vector<MissionSample> samples;
};

/// The drawing of `world`: each member as built, moved by a seeded as-built error (the markers stay
/// where they were surveyed, on the built structure), connected.
mission::Drawing drawing_of(const world::World& world, const core::RobotFacts& facts, double as_built_m, double as_built_deg,
                            std::uint64_t seed, const mission::DrawingParams& params = {});

/// Runs one mission and evaluates it; writes report.json and the pictures to out_dir when set:
/// top.png and oblique.png (the structure, the path by mode, jump points, the defect maps), one
/// storyboard_jumpN.png per jump (six moments, like the paper's Fig. 14) and mission.mp4 (the
/// whole mission from the oblique view, 20 robot-seconds per video second... see docs/mission.md).
MissionRun run_mission(const world::World& world, const kinematics::RobotModel& robot, const core::RobotFacts& facts,
                       const inspection::Segmenter* segmenter, const MissionRunOptions& options);

}  // namespace ara::bench
