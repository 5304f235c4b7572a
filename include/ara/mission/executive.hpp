#pragma once
// The paper's Fig. 1 as one executive over the hal: localise (markers fused with encoder + IMU
// odometry), perceive (the switching decision on the depth frame), mobile (a coverage lane over
// the surface, tracked by the mixed PID through the hal, both arrays untouched, the CNN's defect
// map on the perceived plane), inch-worm (perception's landing candidates -> landing choice and
// RRT-Connect -> the paper's sequence through the hal, every contact confirmed by both sensors
// before the other foot lets go), route (the members in the order planned over the drawing) and
// safety (a fault holds the robot on touched magnets and ends the mission; nothing is released).
// It sees the robot only through hal::Robot and the structure only through its Drawing.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <Eigen/Geometry>
#include "ara/control/mobile.hpp"
#include "ara/core/camera.hpp"
#include "ara/hal/hal.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "ara/localization/edge_matcher.hpp"
#include "ara/mission/drawing.hpp"
#include "ara/mission/views.hpp"
#include "ara/perception/plane_edges.hpp"
#include "ara/perception/switching.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/core/params.hpp"

namespace ara::inspection {
class Segmenter;
class DefectMap;
}

namespace ara::mission {

/// The executive's modes (the state machine's states, as its events report them).
enum class Mode { start, localise, perceive, mobile, inchworm, hold, done };
const char* to_string(Mode mode);

/// How a mission ended (as the executive knows it; the evaluator adds `fell`, which it can see).
enum class MissionStatus { completed, stuck, aborted };
const char* to_string(MissionStatus status);

struct MissionParams {
  perception::SwitchingParams perception;
  control::DriveParams drive;
  control::TrackingParams tracking;
  planning::JumpExecutionParams jump;
  localization::LocalizerParams localizer;
  core::CameraIntrinsics camera;           // the depth camera's (colour and depth share them)
  double control_rate_hz = 50.0;
  double frame_every_m = 0.04;
  double reach_m = 0.36;
  double edge_clearance_m = 0.02;
  double settle_s = 1.0;
  double magnet_timeout_s = 3.0;
  double start_sigma_xy = 1e-4;
  double start_sigma_phi = 1e-4;
  double seat_sigma_m = 0.002;
  double marker_sigma_xy = 0.004;
  double marker_sigma_phi = 0.01;
  bool edge_fixes = true;
  double edge_fix_max_tilt_deg = 8.0;
  bool plane_fixes = true;
  double plane_fix_min_steepness_deg = 45.0;
  double plane_fix_min_area_m2 = 0.05;
  double plane_fix_max_incidence_deg = 60.0;
  double plane_fix_sigma_m = 0.01;
  double plane_fix_sigma_rad = 0.02;
  perception::PlaneEdgeParams edges;
  localization::EdgeMatchParams edge_match;
  double member_tolerance_m = 0.03;
  double fresh_plane_sigmas = 3.0;
  double fresh_plane_max_tilt_deg = 10.0;
  double map_cell_m = 0.01;
  bool weigh_map_votes = true;
  bool map_on_measured_planes = true;
  double map_plane_max_tilt_deg = 3.0;
  double fix_blend_s = 2.0;
  double plane_tolerance_m = 0.012;
  double candidate_step_m = 0.05;
  double drawn_margin_m = 0.02;
  double released_gap_m = 0.006;          // m, a released array's gap when its foot's sole is on steel (the microcontroller's setting)
  double touch_tolerance_m = 0.0003;
  double sensor_spacing_m = 0.16;          // m, between an array's left and right distance sensors (robot.yaml's magnets.width)
  double level_tolerance_m = 0.00015;
  double standoff_m = 0.0002;
  double guard_settle_s = 0.3;
  double guard_max_m = 0.02;
  double approach_stop_m = 0.0025;
  double guard_creep_m = 0.002;
  double relax_torque_nm = 3.0;
  double relax_s = 0.3;
  double seat_torque_nm = 1.0;
  bool survey = true;
  ViewParams views;
  bool still_updates = false;
  double foot_body_length_m = 0.19;        // m, robot.yaml's foot_body: what must stay over the face in a turn
  double foot_body_width_m = 0.21;
  double turn_clearance_m = 0.01;
  double turn_rate = 0.6;
  double turn_gain = 2.0;
  double inspect_range_m = 0.8;
  double turn_accel = 0.5;
  double turn_tolerance_rad = 0.02;
  double turn_frame_rad = 0.35;
  double turn_timeout_s = 60;
  double turn_position_sigma_m = 0.01;
  double turn_pivot_offset_m = 0.01;
  double turn_min_rate = 0.105;  // rad/s, 6 deg/s
  double turn_rate_settle_s = 1.0;
  double turn_rate_window_s = 2.0;
  int max_candidates = 40;
  int reach_ik_attempts = 20;
  double stance_step_m = 0.02;
  int min_reachable = 6;
  int mount_calibration_frames = 10;
  int max_jumps = 8;
  double max_sim_time_s = 900.0;
  std::uint64_t seed = 1;  // the planners' (the run's --seed; not in visit())

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, control_rate_hz, "Hz", "wheel and odometry loop");
    ARA_PARAM(v, frame_every_m, "m", "of travel between camera frames while driving");
    ARA_PARAM(v, reach_m, "m", "the nominal stance before a jump: the best landing this far ahead of foot A (the paper's jump: 0.35); the stance search goes back from there until enough landings are within reach");
    ARA_PARAM(v, edge_clearance_m, "m", "a lane ends this far before the drawn face's edge (plus the foot)");
    ARA_PARAM(v, settle_s, "s", "at the start, for the magnets to reach their modes");
    ARA_PARAM(v, magnet_timeout_s, "s", "for an array to report the commanded mode");
    ARA_PARAM(v, start_sigma_xy, "m", "how well the odometry takes the start given to it to be known (each axis); the start is given to 5 mm and 0.5 deg, but with those the batch lost completed runs (docs/mission.md, Limits)");
    ARA_PARAM(v, start_sigma_phi, "rad", "its heading");
    ARA_PARAM(v, seat_sigma_m, "m", "a jump's landing, from the seated joint angles, adds this to the position's uncertainty (each axis)");
    ARA_PARAM(v, marker_sigma_xy, "m", "a marker fix's standard deviation");
    ARA_PARAM(v, marker_sigma_phi, "rad", "");
    ARA_PARAM(v, edge_fixes, "", "every frame, the edges of the face the robot stands on, as the camera sees them, matched to the drawing's (localization/edge_matcher.hpp) and fused into the odometry along what they fix");
    ARA_PARAM(v, edge_fix_max_tilt_deg, "deg", "a standing face whose drawn plane is tilted more than this from the plane the robot stands on is not matched");
    ARA_PARAM(v, plane_fixes, "", "every frame, the planes of the members the robot does not stand on (a wall ahead), as measured, against their drawn planes: the normal's direction about the standing plane's fixes the heading, the distance the position along it");
    ARA_PARAM(v, plane_fix_min_steepness_deg, "deg", "a plane fixes only if its normal is at least this far from the standing plane's (a plane parallel to it fixes neither)");
    ARA_PARAM(v, plane_fix_min_area_m2, "m^2", "and only if at least this much of it is in view");
    ARA_PARAM(v, plane_fix_max_incidence_deg, "deg", "and only if the camera sees it within this angle of its normal");
    ARA_PARAM(v, plane_fix_sigma_m, "m", "a plane fix's standard deviation along its normal (each frame; the drawing's as-built error is up to 5 mm)");
    ARA_PARAM(v, plane_fix_sigma_rad, "rad", "its heading's");
    ARA_PARAM(v, edges, "", "the standing plane's edges in the depth frame (perception/plane_edges.hpp)");
    ARA_PARAM(v, edge_match, "", "their match to the drawn face's edges");
    ARA_PARAM(v, member_tolerance_m, "m", "how far off a drawn face a perceived point may be and still be on it");
    ARA_PARAM(v, fresh_plane_sigmas, "", "the fresh frame before a jump: the target's plane may lie off its drawn one by member_tolerance_m and this many sigmas of the estimate along its normal (a survey turn's drift), its normal within fresh_plane_max_tilt_deg of the drawn one");
    ARA_PARAM(v, fresh_plane_max_tilt_deg, "deg", "how far the target plane's normal in that fresh frame may be off the drawn one");
    ARA_PARAM(v, map_cell_m, "m", "defect-map cell");
    ARA_PARAM(v, fix_blend_s, "s", "while driving, the tracker takes a fix's step in the estimate over this time constant (0: at once)");
    ARA_PARAM(v, weigh_map_votes, "", "each frame's votes in the defect map weigh by the estimate's uncertainty (inspection::PoseUncertainty); off: every vote alike");
    ARA_PARAM(v, map_on_measured_planes, "", "each frame's defect mask is laid on a member through the camera pose moved so that the plane the frame measured on that member lies on its drawn face (its tilt and distance from the depth, not from the estimate); off: through the estimate alone");
    ARA_PARAM(v, map_plane_max_tilt_deg, "deg", "a measured plane tilted more than this from the member's drawn face leaves that frame's pose as the estimate has it");
    ARA_PARAM(v, plane_tolerance_m, "m", "a depth point this close to a perceived plane is on it (for the map)");
    ARA_PARAM(v, candidate_step_m, "m", "grid of landings over a perceived plane's drawn face");
    ARA_PARAM(v, drawn_margin_m, "m", "a landing or follower placement only the drawing vouches for stays this far inside its face");
    ARA_PARAM(v, touch_tolerance_m, "m", "the guarded touch-down stops with the sole this close to the steel");
    ARA_PARAM(v, level_tolerance_m, "m", "|left - right| the guarded touch-down leaves (the array faults beyond 0.3 mm)");
    ARA_PARAM(v, standoff_m, "m", "the guarded move aims the sole this far above the steel (the arm must not press it in)");
    ARA_PARAM(v, guard_settle_s, "s", "the arm settles this long before the sensors are read");
    ARA_PARAM(v, guard_max_m, "m", "how far it may move the swing foot in all");
    ARA_PARAM(v, approach_stop_m, "m", "the swing foot's approach stops where either sensor reads its sole this close to the steel (the steel nearer than planned: the arm would press into it and pry the standing foot up)");
    ARA_PARAM(v, guard_creep_m, "m", "steps along its normal while neither sensor sees steel (farther than planned; the sensors see 4 mm beyond the released gap)");
    ARA_PARAM(v, relax_torque_nm, "N m", "every joint while both feet are touched, for relax_s: the closed chain");
    ARA_PARAM(v, relax_s, "s", "lets go of its servos' strain before the standing foot is released");
    ARA_PARAM(v, seat_torque_nm, "N m", "the swing foot's pitch joint (j6 next to foot B, j1 next to foot A) while its array engages: below the magnets' pull, so the sole seats flat on the steel (the two sensors measure roll, nothing measures pitch)");
    ARA_PARAM(v, survey, "", "a full turn in place before each jump and on a level last member where the views left the face seen less than views.target_seen: the camera, looking ahead, sees the face all round");
    ARA_PARAM(v, views, "", "where to look next on a level face (mission/views.hpp)");
    ARA_PARAM(v, still_updates, "", "at every stop, once no wheel has moved a tick for 0.2 s, zero-velocity updates of the odometry (the gyro learns its bias: Odometry::still); off by default until measured against the batch (docs/mission.md)");
    ARA_PARAM(v, turn_clearance_m, "m", "of the feet's bodies from the drawn face's edges during a turn");
    ARA_PARAM(v, turn_rate, "rad/s", "the wheel speeds' commanded turn rate (the skid turns slower)");
    ARA_PARAM(v, turn_gain, "1/s", "on the heading error (gyro-fused odometry)");
    ARA_PARAM(v, inspect_range_m, "m", "pixels farther from the camera are not mapped (too few pixels per cell)");
    ARA_PARAM(v, turn_accel, "rad/s^2", "the commanded turn rate's ramp");
    ARA_PARAM(v, turn_tolerance_rad, "", "the heading is reached");
    ARA_PARAM(v, turn_frame_rad, "", "a frame every this much turn");
    ARA_PARAM(v, turn_timeout_s, "s", "per half turn, and no less for a smaller one (the skid turns 360 deg in 53-60 s on the generated floors: a full turn gets twice this)");
    ARA_PARAM(v, turn_position_sigma_m, "m", "of foot A's position set from a turn's geometry");
    ARA_PARAM(v, turn_pivot_offset_m, "m", "the skid turns about a point this far from the feet's midpoint, on the inside of the turn (measured on the simulated robot: 8-11 mm, both ways round, docs/mission.md); a real robot's is measured the same way");
    ARA_PARAM(v, turn_min_rate, "rad/s", "a turn in place that turns slower than this (the gyro's rate, turn_rate_settle_s after the commanded rate is up, over turn_rate_window_s) goes the other way round instead, once: the skid's slowest steady rate (about 5 deg/s against 7 and 10.6) is the one whose pivot walks 8-9 cm off the feet's midpoint (docs/mission.md); 0: off");
    ARA_PARAM(v, turn_rate_settle_s, "s", "the commanded rate is up this long before the turn's rate is measured");
    ARA_PARAM(v, turn_rate_window_s, "s", "the turn's rate is measured over this long");
    ARA_PARAM(v, max_candidates, "", "landings handed to the landing choice: those within the arm's reach first, each group best first");
    ARA_PARAM(v, reach_ik_attempts, "", "IK restarts of the reach check (landing and stand-off within the joint limits) that orders the landings and chooses the stance");
    ARA_PARAM(v, stance_step_m, "m", "where foot A stops before a jump: searched in these steps along the lane that is left");
    ARA_PARAM(v, min_reachable, "", "the stance nearest to reach_m from the best landing that has at least this many landings within reach");
    ARA_PARAM(v, mount_calibration_frames, "",
              "the camera mount's roll, pitch and height are corrected on the surface the sole stands on, a running mean over this many frames; 0: off");
    ARA_PARAM(v, max_jumps, "", "jumps at most in one mission");
    ARA_PARAM(v, max_sim_time_s, "s", "of robot time: the outer safety net (status aborted)");
  }

  void validate() const;
};

struct MissionEvent {
  double t = 0.0;
  Mode mode = Mode::start;
  std::string what;
};

/// One member's corrosion map as the robot made it (cells in the drawing's member frame).
struct MemberInspection {
  int member = -1;
  bool visited = false;
  int frames = 0;
  std::shared_ptr<inspection::DefectMap> map;  // null until a frame saw the member
};

struct JumpRecord {
  double t_start = 0.0, t_end = 0.0;
  std::string from, to;        // drawing member names ("" when unknown)
  bool succeeded = false;
  std::string status;          // planning::JumpExecutionStatus, or the hal step that failed
  std::string reason;
  Eigen::Isometry3d T_world_a_before = Eigen::Isometry3d::Identity();  // estimates
  Eigen::Isometry3d T_world_b_landed = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_a_after = Eigen::Isometry3d::Identity();
};

struct MissionReport {
  MissionStatus status = MissionStatus::stuck;
  std::string reason;
  std::vector<int> route;                  // drawing indices, planned order
  std::vector<MemberInspection> members;   // one per drawing member
  std::vector<JumpRecord> jumps;
  std::vector<MissionEvent> events;
  int frames = 0, marker_fixes = 0, edge_fixes = 0, plane_fixes = 0;
  double cnn_ms = 0, perception_ms = 0, localization_ms = 0, planning_ms = 0, capture_ms = 0;  // wall time by part
  bool fault = false;                      // a magnet fault or a lost grip held the robot
  // The correction the executive applies to the camera's calibrated mount (base frame, pre-multiplied:
  // T_base_camera used = camera_mount_correction * T_base_camera calibrated), learnt on the standing
  // surface, and from how many frames.
  Eigen::Isometry3d camera_mount_correction = Eigen::Isometry3d::Identity();
  int mount_calibration_frames = 0;
};

class Executive {
 public:
  /// `segmenter` may be null (no inspection). `start` is the operator's placement of foot A (the base)
  /// on the drawing, to within what markers then correct. Throws InputError for bad parameters.
  Executive(hal::Robot body, const kinematics::RobotModel& robot, Drawing drawing, MissionParams params,
            const inspection::Segmenter* segmenter, const Eigen::Isometry3d& start);
  ~Executive();
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;

  /// Runs the mission to its end: every member of the route visited (completed), no way on
  /// (stuck), or a fault, a stopped body or the time limit (aborted). Never throws for what the
  /// robot meets.
  const MissionReport& run(std::optional<std::string> goal = std::nullopt);

  /// What the executive believes now: T_world_base (foot A's sole), and its mode.
  Eigen::Isometry3d estimate() const;
  Mode mode() const { return mode_; }
  const MissionReport& report() const { return report_; }
  const Drawing& drawing() const { return drawing_; }

 private:
  struct Impl;
  friend struct Impl;
  std::unique_ptr<Impl> impl_;
  Drawing drawing_;
  Mode mode_ = Mode::start;
  MissionReport report_;
};

}  // namespace ara::mission
