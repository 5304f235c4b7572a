#pragma once
// Where to look next on a face: the mobile robot's next move (a turn in place, then a straight
// drive forwards) that shows its camera the most of what its own map has not seen yet, per second
// of robot time. Greedy, one move at a time: the executive moves, looks, and plans again from what
// its map then holds, so what the camera really saw (not this prediction) decides the next move.
// The camera looks down ahead, so what lies under and behind the robot needs the robot turned round
// and away from it; every move must leave the robot a way back to where the views began (the
// executive's next step starts there).
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "ara/control/mobile.hpp"
#include "ara/core/camera.hpp"
#include "ara/core/params.hpp"
#include "ara/core/polygon.hpp"

namespace ara::mission {

struct ViewParams {
  bool enabled = true;
  double target_seen = 0.97;
  double sample_m = 0.02;
  double turn_step_deg = 30.0;
  double min_gain = 0.05;
  int max_moves = 12;
  double image_margin = 0.05;
  double move_overhead_s = 2.0;
  double budget_s = 300.0;
  double turn_rate = 0.12;
  double home_within_m = 0.3;
  double return_within_m = 0.05;
  double max_turn_deg = 360.0;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, enabled, "", "on a level face, before its lane, moves that show the camera what the lane will not (under and behind the start, the sides); on since 2026-12-22: over seeds 1-200 the map's IoU 0.663 -> 0.683, completed 184 -> 183 (docs/mission.md)");
    ARA_PARAM(v, target_seen, "", "no more moves once the map has seen this fraction of the face");
    ARA_PARAM(v, sample_m, "m", "the face's unseen map cells are sampled on this grid for the prediction");
    ARA_PARAM(v, turn_step_deg, "deg", "candidate turns are the multiples of this, either way, up to 180");
    ARA_PARAM(v, min_gain, "", "a move must be predicted to show at least this fraction of the face (at 1 %, turns of 120-330 deg for 1 % more drifted the estimate: two_slabs seeds 8 and 13)");
    ARA_PARAM(v, max_moves, "", "moves at most per face");
    ARA_PARAM(v, image_margin, "", "of the image's width and height on each side: a sample predicted this near the image's edge does not count as seen");
    ARA_PARAM(v, move_overhead_s, "s", "the time a move costs beyond its motion (settling, the frame at its end)");
    ARA_PARAM(v, budget_s, "s", "of robot time for one face's moves, the way back included");
    ARA_PARAM(v, home_within_m, "m", "the moves begin and end at the nearest place this far along the lane at most where the robot can turn round and a marker is in view (the marker's fix takes out what the turns' skid moved)");
    ARA_PARAM(v, return_within_m, "m", "the way back drives to where the views began only from farther than this; nearer, it only turns to the heading there (the turns' skid moves the feet by centimetres, and a turn to face a point 2 cm away may leave no room to drive or to turn back)");
    ARA_PARAM(v, max_turn_deg, "deg", "the moves and the way back turn this much at most in all: each half turn's skid moves the feet by 2-4 cm that nothing measures (one look back and the turn home: 360)");
    ARA_PARAM(v, turn_rate, "rad/s", "a turn in place's mean rate as the robot turns it, for a move's time (the skid: the wheels' commanded 0.6 turn 180 deg in 20-36 s on two_slabs)");
  }
  /// Throws ParameterError naming the field.
  void validate() const;
};

/// The robot as the view planner needs it: foot A's pose (the odometry's Pose2 on the standing
/// plane) to the camera, the two motions and where they fit.
struct ViewModel {
  core::CameraIntrinsics camera;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();  // foot A's base frame to the optical frame
  double range_m = 0.8;        // pixels farther from the camera are not mapped
  double turn_frame_rad = 0.35;  // a frame every this much turn (and one at its end)
  double frame_every_m = 0.04;   // a frame every this much drive
  double speed = 0.05;           // m/s
  std::function<Eigen::Isometry3d(const control::Pose2&)> world;         // foot A's pose in the world (the map's frame)
  std::function<control::Pose2(const control::Pose2&, double)> turned;   // after turning in place by a (rad)
  std::function<bool(const control::Pose2&, double)> turn_fits;          // the turn by a (rad) from there keeps the feet on the face
  std::function<double(const control::Pose2&)> room_ahead;               // m of straight drive that keeps the feet on the face
  std::function<bool(const control::Pose2&)> can_return;                 // the way back to the views' start fits (null: any)
  std::function<double(const control::Pose2&)> return_turn;              // rad the way back turns (null: none)
  double turn_left = 1e9;                                                // rad the move and the way back may turn
};

struct ViewMove {
  double turn = 0.0;   // rad, first
  double drive = 0.0;  // m, then, forwards
  double turn_after = 0.0;  // rad, last (0, a quarter or a half turn)
  int gain = 0;        // samples predicted to be seen for the first time
  double seconds = 0;  // predicted
};

/// The camera, with foot A at q, sees p_world: in front of it, within range_m and inside the image
/// less image_margin on each side.
bool sees(const ViewModel& model, const ViewParams& params, const control::Pose2& q, const Eigen::Vector3d& p_world);

/// The frames a move takes (foot A's pose at each), as the executive's turn and drive take them.
std::vector<control::Pose2> move_frames(const ViewModel& model, const control::Pose2& q, double turn, double drive);

/// The move with the most samples of `unseen` (world points) predicted seen per second, among the
/// turns by multiples of turn_step_deg (0 included), each followed by a drive of 0 to room_ahead in
/// frame_every_m steps and then by no turn, a quarter turn either way or a half turn (a drive back
/// along a lane sees nothing new until the robot turns round at its end: one step of greed does not
/// find that); none when no move that fits shows min_gain * face_samples of them.
std::optional<ViewMove> next_view(const std::vector<Eigen::Vector3d>& unseen, int face_samples, const control::Pose2& q,
                                  const ViewModel& model, const ViewParams& params);

/// Foot A's world poses on a face (T_world_member: top face z = 0; `face` in member x-y) from which
/// the robot stands there in its mobile configuration: both feet's bodies (`foot_body`: length,
/// width; foot B at T_a_b from foot A) inside the face. A grid of step_m over the face's bounds,
/// every step_rad of heading.
std::vector<Eigen::Isometry3d> stances_on(const Eigen::Isometry3d& T_world_member, const core::Region& face, const Eigen::Isometry3d& T_a_b,
                                          const Eigen::Vector2d& foot_body, double step_m, double step_rad);

/// For each of `points` (world, on a face whose outward normal is `normals`' entry): whether the
/// camera (`camera`, mounted at T_base_camera on foot A, pixels within range_m) sees it, in the
/// image and from in front of its face, from one of `stances` (foot A's world poses) at least.
/// Geometry only, nothing occludes: what no stance sees, no mission can map (an upper bound on a
/// map's coverage). Throws InputError when the two lists differ in length.
std::vector<char> seeable(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals, const std::vector<Eigen::Isometry3d>& stances,
                          const core::CameraIntrinsics& camera, const Eigen::Isometry3d& T_base_camera, double range_m);

}  // namespace ara::mission
