#pragma once
// Scenarios with known answers, run on the MuJoCo robot through the hal: parked on a vertical wall
// (both arrays untouched: it holds; released: it falls), cantilevered from one touched foot (holds;
// set to untouched: falls), driving straight (encoder odometry against the true travel), and the
// paper's inch-worm jump (planned, then executed through the hal: tracking and landing against FK).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/sim/simulation.hpp"

namespace ara::sim {

enum class Scenario { park_wall, cantilever, drive, jump };
/// held (stood to the end), fell, completed (drive and jump reached their end), failed (a jump step
/// did not complete: the reason says which), faulted (a magnet controller latched a fault).
enum class ScenarioStatus { held, fell, completed, failed, faulted };
const char* to_string(ScenarioStatus s);
const char* to_string(Scenario s);
Scenario scenario_from_string(const std::string& name);  // throws InputError listing the names

struct ScenarioOptions {
  Scenario scenario = Scenario::park_wall;
  std::uint64_t seed = 1;
  std::vector<Fault> faults;
  double duration_s = 0.0;       // s; 0: the scenario's own (park-wall 60, cantilever 10, drive and jump: until done)
  /// park-wall: both arrays are commanded released at this time; cantilever: the touched array is
  /// commanded untouched (< 0: never).
  double switch_at_s = -1.0;
  double drive_distance_m = 1.0;  // drive: how far (less where the member ends)
  double drive_speed_m_s = 0.05;  // drive
  /// jump: foot A's sole (world) and the landing candidates for foot B (world, preference order);
  /// empty: the paper's jump on worlds/two_slabs.yaml (ara plan-jump's demo).
  std::optional<Eigen::Isometry3d> standing;
  std::vector<Eigen::Isometry3d> targets;
  double camera_rate_hz = 0.0;    // > 0: render a frame at this rate (for the speed benchmark)
  double sample_rate_hz = 50.0;   // rate of the recorded samples
  SimParams sim;
};

struct ScenarioSample {
  double t = 0;
  double displacement_a_mm = 0, displacement_b_mm = 0;  // each foot's sole from where it settled
  double gap_a_mm = 0, gap_b_mm = 0;                    // mean of each array's true gaps
  double adhesion_a_n = 0, adhesion_b_n = 0;
  int status_a = 0, status_b = 0;                       // control::MagnetStatus
  double kinetic_j = 0;
  double tracking_error_rad = 0;                        // max over the joints of |reference - true|
};

struct ScenarioEvent {
  double t = 0;
  std::string what;
};

struct ScenarioResult {
  std::string scenario;
  ScenarioStatus status = ScenarioStatus::failed;
  FallReport fall;
  std::string reason;
  double sim_time_s = 0, wall_time_s = 0, realtime_factor = 0;
  int frames = 0;                                  // camera frames rendered
  double max_displacement_mm[2] = {0, 0};          // feet, from where they settled
  // drive
  double commanded_m = 0, travelled_m = 0, odometry_m = 0, odometry_error_mm = 0;
  // jump
  double tracking_rms_rad = 0, tracking_max_rad = 0;
  double landing_error_mm = -1, landing_error_deg = -1;    // foot B against FK of the planned landing (-1: none)
  double follower_error_mm = -1, follower_error_deg = -1;  // foot A against its planned place
  double peak_kinetic_j = 0, peak_contact_n = 0, min_standing_adhesion_n = 0;
  double potential_gain_j = 0;                     // the robot's potential energy at the end minus after settling
  kinematics::JointVector peak_torque_nm = kinematics::JointVector::Zero();  // |joint torque|, each joint's largest
  std::vector<ScenarioEvent> events;
  std::vector<ScenarioSample> samples;
  std::string mjcf;  // the model the scenario ran (robot where it started)
};

/// Runs the scenario on `world` (the robot placed on the largest member of the kind it needs:
/// vertical for park-wall and cantilever, horizontal for drive). Throws InputError when the world
/// has no such member or the options are bad; everything that happens to the robot is in the result.
ScenarioResult run_scenario(const world::World& world, const kinematics::RobotModel& robot, const core::RobotFacts& facts,
                            const ScenarioOptions& options);

/// T_world_foot of a sole on `member`'s top face at face coordinates `uv`, its x along `x_hint`
/// (world) projected on the face.
Eigen::Isometry3d on_face(const world::Member& member, const Eigen::Vector2d& uv, const Eigen::Vector3d& x_hint);

}  // namespace ara::sim
