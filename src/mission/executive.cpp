#include "ara/mission/executive.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/random.hpp"
#include "ara/core/validate.hpp"
#include "ara/inspection/defect_map.hpp"
#include "ara/inspection/segnet.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/localization/marker_localizer.hpp"

namespace ara::mission {

namespace {

using control::MagnetMode;
using control::MagnetStatus;
using hal::Foot;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

MagnetStatus status_for(MagnetMode mode) {
  return mode == MagnetMode::touched ? MagnetStatus::touched : mode == MagnetMode::untouched ? MagnetStatus::untouched : MagnetStatus::released;
}

// The colour image at half resolution (2 x 2 means): the CNN's input size.
core::RgbImage half(const core::RgbImage& im) {
  core::RgbImage out(im.width / 2, im.height / 2);
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u)
      for (int c = 0; c < 3; ++c)
        out.px(u, v)[c] = static_cast<std::uint8_t>(
            (im.px(2 * u, 2 * v)[c] + im.px(2 * u + 1, 2 * v)[c] + im.px(2 * u, 2 * v + 1)[c] + im.px(2 * u + 1, 2 * v + 1)[c] + 2) / 4);
  return out;
}

core::CameraIntrinsics halved(const core::CameraIntrinsics& K) {
  core::CameraIntrinsics h = K;
  h.width = K.width / 2, h.height = K.height / 2;
  h.fx = K.fx / 2, h.fy = K.fy / 2;
  h.cx = (K.cx - 0.5) / 2, h.cy = (K.cy - 0.5) / 2;
  return h;
}

// The rigid motion that puts a drawn member's top face (T_member, any frame) on the plane the robot
// measured (point p, unit normal n, same frame): turned about the face's point nearest p so that its
// normal is n, then shifted along n onto p. The drawing's as-built error is thus corrected where the
// robot looks: under its standing foot and at the landing it perceived.
Eigen::Isometry3d onto_plane(const Eigen::Isometry3d& T_member, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  const Eigen::Vector3d nm = T_member.linear().col(2);
  const Eigen::Vector3d p0 = p - nm.dot(p - T_member.translation()) * nm;  // on the drawn face's plane
  return Eigen::Translation3d(p0 + n.dot(p - p0) * n) * Eigen::Quaterniond::FromTwoVectors(nm, n) * Eigen::Translation3d(-p0);
}

void register_to_plane(planning::Mesh& mesh, const Eigen::Isometry3d& T_base_member, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  const Eigen::Isometry3d C = onto_plane(T_base_member, p, n);
  for (auto& v : mesh.vertices) v = C * v;
}

// T_footA_footB of a landing rotated by `yaw` about its normal.
Eigen::Isometry3d yawed(const Eigen::Isometry3d& T, double yaw) { return T * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()); }

}  // namespace

const char* to_string(Mode m) {
  switch (m) {
    case Mode::start: return "start";
    case Mode::localise: return "localise";
    case Mode::perceive: return "perceive";
    case Mode::mobile: return "mobile";
    case Mode::inchworm: return "inchworm";
    case Mode::hold: return "hold";
    case Mode::done: return "done";
  }
  return "?";
}

const char* to_string(MissionStatus s) {
  switch (s) {
    case MissionStatus::completed: return "completed";
    case MissionStatus::stuck: return "stuck";
    case MissionStatus::aborted: return "aborted";
  }
  return "?";
}

void MissionParams::validate() const {
  perception.validate();
  drive.validate();
  tracking.validate();
  jump.validate();
  localizer.validate();
  camera.validate();
  core::require_positive("mission.control_rate_hz", control_rate_hz);
  core::require_in_range("mission.mount_calibration_frames", mount_calibration_frames, 0, 1e6);
  core::require_positive("mission.frame_every_m", frame_every_m);
  core::require_positive("mission.reach_m", reach_m);
  core::require_non_negative("mission.edge_clearance_m", edge_clearance_m);
  core::require_non_negative("mission.settle_s", settle_s);
  core::require_positive("mission.magnet_timeout_s", magnet_timeout_s);
  core::require_positive("mission.marker_sigma_xy", marker_sigma_xy);
  core::require_positive("mission.marker_sigma_phi", marker_sigma_phi);
  core::require_positive("mission.member_tolerance_m", member_tolerance_m);
  core::require_in_range("mission.fresh_plane_sigmas", fresh_plane_sigmas, 0.0, 10.0);
  core::require_positive("mission.start_sigma_xy", start_sigma_xy);
  core::require_positive("mission.start_sigma_phi", start_sigma_phi);
  core::require_non_negative("mission.seat_sigma_m", seat_sigma_m);
  core::require_in_range("mission.fix_blend_s", fix_blend_s, 0.0, 60.0);
  core::require_in_range("mission.fresh_plane_max_tilt_deg", fresh_plane_max_tilt_deg, 0.0, 90.0);
  core::require_in_range("mission.edge_fix_max_tilt_deg", edge_fix_max_tilt_deg, 0.0, 90.0);
  core::require_in_range("mission.plane_fix_min_steepness_deg", plane_fix_min_steepness_deg, 1.0, 90.0);
  core::require_non_negative("mission.plane_fix_min_area_m2", plane_fix_min_area_m2);
  core::require_in_range("mission.plane_fix_max_incidence_deg", plane_fix_max_incidence_deg, 0.0, 90.0);
  core::require_positive("mission.plane_fix_sigma_m", plane_fix_sigma_m);
  core::require_positive("mission.plane_fix_sigma_rad", plane_fix_sigma_rad);
  core::require_positive("mission.map_cell_m", map_cell_m);
  core::require_in_range("mission.map_plane_max_tilt_deg", map_plane_max_tilt_deg, 0.0, 90.0);
  core::require_positive("mission.plane_tolerance_m", plane_tolerance_m);
  core::require_positive("mission.candidate_step_m", candidate_step_m);
  core::require_positive("mission.released_gap_m", released_gap_m);
  core::require_positive("mission.touch_tolerance_m", touch_tolerance_m);
  core::require_positive("mission.guard_max_m", guard_max_m);
  core::require_positive("mission.approach_stop_m", approach_stop_m);
  core::require_positive("mission.guard_creep_m", guard_creep_m);
  core::require_non_negative("mission.seat_torque_nm", seat_torque_nm);
  core::require_non_negative("mission.relax_torque_nm", relax_torque_nm);
  core::require_non_negative("mission.relax_s", relax_s);
  core::require_positive("mission.foot_body_length_m", foot_body_length_m);
  core::require_positive("mission.foot_body_width_m", foot_body_width_m);
  core::require_non_negative("mission.turn_clearance_m", turn_clearance_m);
  core::require_positive("mission.turn_rate", turn_rate);
  core::require_positive("mission.turn_gain", turn_gain);
  core::require_positive("mission.turn_accel", turn_accel);
  core::require_positive("mission.inspect_range_m", inspect_range_m);
  core::require_positive("mission.turn_tolerance_rad", turn_tolerance_rad);
  core::require_positive("mission.turn_frame_rad", turn_frame_rad);
  core::require_positive("mission.turn_timeout_s", turn_timeout_s);
  core::require_positive("mission.turn_position_sigma_m", turn_position_sigma_m);
  core::require_in_range("mission.turn_pivot_offset_m", turn_pivot_offset_m, -0.1, 0.1);
  core::require_non_negative("mission.turn_min_rate", turn_min_rate);
  core::require_non_negative("mission.turn_rate_settle_s", turn_rate_settle_s);
  core::require_positive("mission.turn_rate_window_s", turn_rate_window_s);
  core::require_non_negative("mission.guard_settle_s", guard_settle_s);
  core::require_non_negative("mission.standoff_m", standoff_m);
  core::require_positive("mission.sensor_spacing_m", sensor_spacing_m);
  core::require_positive("mission.level_tolerance_m", level_tolerance_m);
  core::require_non_negative("mission.drawn_margin_m", drawn_margin_m);
  core::require_in_range("mission.max_candidates", max_candidates, 1, 10000);
  core::require_in_range("mission.reach_ik_attempts", reach_ik_attempts, 1, 10000);
  core::require_positive("mission.stance_step_m", stance_step_m);
  core::require_in_range("mission.min_reachable", min_reachable, 1, 10000);
  core::require_in_range("mission.max_jumps", max_jumps, 0, 1000);
  core::require_positive("mission.max_sim_time_s", max_sim_time_s);
  views.validate();
  edges.validate();
  edge_match.validate();
  if (camera.width % 2 || camera.height % 2) throw core::ParameterError(fmt::format("mission.camera: the image size {}x{} must be even (the CNN sees it halved)", camera.width, camera.height));
}

struct Executive::Impl {
  Executive& ex;
  hal::Robot body;
  const kinematics::RobotModel& robot;
  MissionParams p;
  const inspection::Segmenter* segmenter;
  perception::SwitchingPerception perception;
  Eigen::Isometry3d T_world_surface = Eigen::Isometry3d::Identity();  // the plane of the odometry's Pose2
  control::Odometry odometry;
  bool alive = true;       // the body still runs and time is left
  bool faulted = false;
  perception::Decision last;  // the last switching decision
  bool have_decision = false;
  std::vector<Eigen::Isometry3d> member_inverse;
  std::string candidate_note;  // what the last landing_candidates() call found and why it dropped them
  kinematics::IkSolver reach_ik;     // foot A standing, reach_ik_attempts restarts: the reach check
  kinematics::JointVector mobile_q;  // the arm's angles in the mobile configuration: the reach check's first seed
  double reach_radius = 0.0;         // m, no foot B pose farther from foot A is within the arm's reach
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();  // the last frame's mount, as corrected
  int standing = -1;                 // the drawn member foot A stands on (-1 before the first frame places it)

  Impl(Executive& e, hal::Robot b, const kinematics::RobotModel& r, MissionParams params, const inspection::Segmenter* s,
       const Eigen::Isometry3d& start)
      : ex(e),
        body(b),
        robot(r),
        p(std::move(params)),
        segmenter(s),
        perception(p.perception),
        odometry(p.drive, {}),
        reach_ik(r.a_to_b, reach_ik_params(p)),
        mobile_q(planning::mobile_configuration(r, p.jump)),
        reach_radius(reach_radius_of(r.a_to_b)) {
    if (!body.clock || !body.drive || !body.imu || !body.magnets || !body.arm || !body.camera)
      throw core::InputError("mission: the robot's body lacks a part (clock, drive, imu, magnets, arm and camera are all needed)");
    rebase(start, p.start_sigma_xy, p.start_sigma_phi);
    for (const auto& m : ex.drawing_.members) member_inverse.push_back(m.T_world_member.inverse());
  }

  static kinematics::IkParams reach_ik_params(const MissionParams& p) {
    kinematics::IkParams k;
    k.max_attempts = p.reach_ik_attempts;
    k.seed = p.seed;
    return k;
  }
  // The farthest foot B gets from foot A over 4096 seeded joint vectors within the limits, plus 10 %
  // and 2 cm: only a quick bound in front of the IK (a pose beyond it cannot be reached).
  static double reach_radius_of(const kinematics::SerialChain& chain) {
    const kinematics::JointVector lo = chain.lower(), hi = chain.upper();
    core::SplitMix64 rng{1};
    double r = 0.0;
    for (int i = 0; i < 4096; ++i) {
      kinematics::JointVector q;
      for (int j = 0; j < q.size(); ++j) q[j] = lo[j] + (hi[j] - lo[j]) * rng.uniform();
      r = std::max(r, chain.forward(q).translation().norm());
    }
    return 1.1 * r + 0.02;
  }

  MissionReport& report() { return ex.report_; }
  double now() const { return body.clock->now_s(); }
  void event(const std::string& what) { report().events.push_back({now(), ex.mode_, what}); }
  void enter(Mode m, const std::string& what) {
    ex.mode_ = m;
    event(what);
  }

  // ---- time and safety ----
  bool wait_until(double t) {
    if (!alive) return false;
    if (!body.clock->wait_until(std::min(t, p.max_sim_time_s))) {
      alive = false;
      report().reason = "the robot's body stopped";
      return false;
    }
    if (now() >= p.max_sim_time_s - 1e-9) {
      alive = false;
      report().reason = fmt::format("the mission's time limit ({:.0f} s of robot time) ran out", p.max_sim_time_s);
      return false;
    }
    return true;
  }
  bool wait(double dt) { return wait_until(now() + dt); }
  // A magnet fault anywhere: hold (wheels stopped, both arrays touched) and end.
  bool magnets_healthy() {
    for (Foot f : {Foot::a, Foot::b}) {
      const hal::MagnetReading r = body.magnets->read(f);
      if (r.status == MagnetStatus::fault) {
        hold(fault_text(f, r));
        return false;
      }
    }
    return true;
  }
  static std::string fault_text(Foot f, const hal::MagnetReading& r) {
    return fmt::format("{} magnets: {} (sensors {:.1f} / {:.1f} mm)", hal::to_string(f), control::to_string(r.fault), 1e3 * r.gaps.gap_left_m,
                       1e3 * r.gaps.gap_right_m);
  }
  void hold(const std::string& why) {
    if (faulted) return;
    faulted = true;
    report().fault = true;
    body.drive->command(Foot::a, 0, 0);
    body.drive->command(Foot::b, 0, 0);
    body.magnets->command(Foot::a, MagnetMode::touched);
    body.magnets->command(Foot::b, MagnetMode::touched);
    enter(Mode::hold, "safe hold: " + why + "; both arrays commanded touched, nothing released");
    report().reason = "held after a fault: " + why;
  }

  // ---- localisation ----
  Eigen::Isometry3d estimate() const { return world_of(odometry.pose()); }
  // The estimate's standard deviation (m) along a world direction, its part in the odometry's plane.
  double sigma_along(const Eigen::Vector3d& d_world) const {
    const Eigen::Vector2d d = (T_world_surface.linear().transpose() * d_world).head<2>();
    return std::sqrt(std::max(0.0, d.dot(odometry.covariance().topLeftCorner<2, 2>() * d)));
  }
  // Foot A's pose in the world for a pose in the odometry's plane.
  Eigen::Isometry3d world_of(const control::Pose2& q) const {
    return T_world_surface * Eigen::Translation3d(q.x, q.y, 0.0) * Eigen::AngleAxisd(q.phi, Eigen::Vector3d::UnitZ());
  }
  // The estimate's standard deviations now: position (the larger axis of its covariance) and heading.
  std::pair<double, double> pose_sigmas() const {
    const Eigen::Matrix4d& P = odometry.covariance();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(P.topLeftCorner<2, 2>());
    return {std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())), std::sqrt(std::max(0.0, P(2, 2)))};
  }
  // A new origin for the odometry, foot A's pose there known to sigma_xy (m) and sigma_phi (rad).
  void rebase(const Eigen::Isometry3d& T_world_base, double sigma_xy, double sigma_phi) {
    T_world_surface = T_world_base;
    odometry.reset_pose({}, sigma_xy, sigma_phi);  // the gyro bias learnt so far stays
    const hal::WheelTicks k = body.drive->ticks(Foot::a);
    odometry.set_ticks(static_cast<long>(k.left), static_cast<long>(k.right));
  }
  void odometry_step(double dt) {
    const hal::WheelTicks k = body.drive->ticks(Foot::a);
    odometry.update(static_cast<long>(k.left), static_cast<long>(k.right), body.imu->read().angular_rate.z(), dt);
  }
  // A step of a turn in place: the heading from the gyro, the position from the turn's geometry
  // (follow_turn), not from the skidding wheels.
  void turn_step(double dt) {
    const hal::WheelTicks k = body.drive->ticks(Foot::a);
    odometry.turn_in_place(static_cast<long>(k.left), static_cast<long>(k.right), body.imu->read().angular_rate.z(), dt);
  }
  // One odometry step with the wheels commanded to stop (with still_updates): once no wheel of
  // either foot has moved a tick for still_after_s, the robot is at rest and the step is a
  // zero-velocity update (the gyro learns its bias: Odometry::still); before that, a plain step (the
  // wheels still run down). Without still_updates, the stops step the odometry as before 2026-12-18.
  struct Rest {
    hal::WheelTicks a, b;
    double quiet_s = -1.0;  // < 0: not started
  };
  void rest_step(double dt, Rest& r) {
    const hal::WheelTicks a = body.drive->ticks(Foot::a), b = body.drive->ticks(Foot::b);
    const bool moved = r.quiet_s < 0 || a.left != r.a.left || a.right != r.a.right || b.left != r.b.left || b.right != r.b.right;
    r.quiet_s = moved ? 0.0 : r.quiet_s + dt;
    r.a = a, r.b = b;
    if (r.quiet_s >= still_after_s) {
      odometry.set_ticks(static_cast<long>(a.left), static_cast<long>(a.right));
      odometry.still(body.imu->read().angular_rate.z(), dt);
    } else {
      odometry.update(static_cast<long>(a.left), static_cast<long>(a.right), body.imu->read().angular_rate.z(), dt);
    }
  }
  static constexpr double still_after_s = 0.2;
  bool settle(double seconds) {
    const double dt = 1.0 / p.control_rate_hz;
    if (!p.still_updates) {
      for (double t = 0; t < seconds; t += dt) {
        if (!wait(dt)) return false;
        odometry_step(dt);
      }
      return true;
    }
    Rest r;
    for (double t = 0; t < seconds - 1e-9; t += dt) {
      if (!wait(dt)) return false;
      rest_step(dt, r);
    }
    return true;
  }
  void marker_fix(const core::RgbImage& rgb, const Eigen::Isometry3d& T_base_camera) {
    if (ex.drawing_.markers.markers.empty()) return;
    const auto t0 = Clock::now();
    const localization::Localization loc = localization::localize(rgb, p.camera, ex.drawing_.markers, T_base_camera, p.localizer);
    report().localization_ms += ms_since(t0);
    if (loc.status != localization::LocalizationStatus::ok) return;
    // The fix in the odometry's plane: its in-plane position and heading.
    const Eigen::Isometry3d T = T_world_surface.inverse() * loc.T_world_base;
    const Eigen::Vector3d x = T.linear().col(0);
    const control::Pose2 z{T.translation().x(), T.translation().y(), std::atan2(x.y(), x.x())};
    const control::Pose2 before = odometry.pose();
    odometry.correct(z, p.marker_sigma_xy, p.marker_sigma_phi);
    if (report().marker_fixes++ == 0 || std::hypot(z.x - before.x, z.y - before.y) > 0.01)
      event(fmt::format("marker fix: {:.1f} mm from the odometry", 1e3 * std::hypot(z.x - before.x, z.y - before.y)));
  }

  // The edges of the face foot A stands on, as this frame sees them, matched to the drawing's
  // (localization/edge_matcher.hpp) and fused along what they fix. The standing plane is the base
  // plane: the mount is calibrated onto it. A face that is not this plane in the drawing (off by
  // more than edge_fix_max_tilt_deg) is not matched.
  void edge_fix(const hal::DepthFrame& f) {
    if (!p.edge_fixes || standing < 0) return;
    const auto t0 = Clock::now();
    const DrawnMember& dm = ex.drawing_.members[standing];
    const Eigen::Isometry3d T_plane_member = T_world_surface.inverse() * dm.T_world_member;
    if (T_plane_member.linear()(2, 2) < std::cos(p.edge_fix_max_tilt_deg * std::numbers::pi / 180)) return;
    const Eigen::Isometry3d T_camera_base = f.T_base_camera.inverse();
    const double lo = p.perception.preprocess.pass_axis == 2 ? p.perception.preprocess.pass_min : 0.0;
    const double hi = p.perception.preprocess.pass_axis == 2 ? p.perception.preprocess.pass_max : 1e9;
    std::vector<perception::PlaneEdgePoint> seen_c;
    try {
      seen_c = perception::plane_edges(f.cloud, p.camera, T_camera_base * Eigen::Vector3d(0, 0, p.perception.base_height),
                                       T_camera_base.linear().col(2), lo, hi, p.edges);
    } catch (const core::InputError&) {
      return;  // a frame not at the camera's size: no edges, the marker and odometry stand
    }
    std::vector<localization::SeenEdge> seen;
    seen.reserve(seen_c.size());
    for (const auto& e : seen_c) {
      const Eigen::Vector3d q = f.T_base_camera * e.p, d = f.T_base_camera.linear() * e.outward;
      if (d.head<2>().norm() < 0.5) continue;
      seen.push_back({q.head<2>(), d.head<2>().normalized()});
    }
    Eigen::Matrix3d T2 = Eigen::Matrix3d::Identity();
    const double yaw = std::atan2(T_plane_member.linear()(1, 0), T_plane_member.linear()(0, 0));
    T2.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(yaw).toRotationMatrix();
    T2.topRightCorner<2, 1>() = T_plane_member.translation().head<2>();
    const control::Pose2 q = odometry.pose();
    const localization::EdgeMatch m =
        localization::match_edges(seen, {q.x, q.y, q.phi}, localization::drawn_edges(dm.face, T2), p.edge_match);
    report().localization_ms += ms_since(t0);
    if (m.status != localization::EdgeMatchStatus::ok) return;
    odometry.correct_along({m.pose[0], m.pose[1], m.pose[2]}, m.rows, m.sigmas);
    const control::Pose2 after = odometry.pose();
    if (report().edge_fixes++ == 0 || std::hypot(after.x - q.x, after.y - q.y) > 0.01)
      event(fmt::format("edge fix: {} of {} edge points paired with '{}' (rms {:.1f} mm), {} directions fixed; moved {:.1f} mm, {:.2f} deg",
                        m.paired, m.points, dm.name, 1e3 * m.rms_m, m.rows.size(), 1e3 * std::hypot(after.x - q.x, after.y - q.y),
                        (after.phi - q.phi) * 180 / std::numbers::pi));
  }

  // A measured plane that the estimate's drift may have moved off its member's drawn face: it is that
  // member's while its centroid lies on the face within loose_tolerance (member_tolerance_m and
  // fresh_plane_sigmas of the estimate along the face's normal) and its normal (world frame, either
  // sign) within fresh_plane_max_tilt_deg of the face's. The fresh frame before a jump and the plane
  // fixes both judge so.
  double loose_tolerance(int member) const {
    return p.member_tolerance_m + p.fresh_plane_sigmas * sigma_along(ex.drawing_.members[member].T_world_member.linear().col(2));
  }
  bool within_loose_tilt(int member, const Eigen::Vector3d& n_world) const {
    return std::abs(n_world.normalized().dot(ex.drawing_.members[member].T_world_member.linear().col(2))) >=
           std::cos(p.fresh_plane_max_tilt_deg * std::numbers::pi / 180);
  }

  // The planes of the members the robot does not stand on (a wall ahead), as this frame measures
  // them, against their drawn planes. A plane at an angle to the standing one fixes two of the
  // odometry's three: the direction of its normal about the standing plane's (the heading) and its
  // distance (the position along that direction). A survey turn's drift (about 1 mm/s, 27-45 mm at
  // its end) and the views' turns are taken out where the wall is in view, with no marker. A plane
  // is the drawn member's by the fresh frame's rule (loose_tolerance, within_loose_tilt).
  void plane_fix(const perception::Decision& d) {
    if (!p.plane_fixes || standing < 0) return;
    const double min_horizontal = std::sin(p.plane_fix_min_steepness_deg * std::numbers::pi / 180);
    for (const perception::SurfaceReport& r : d.surfaces) {
      if (r.standing || r.area_m2 < p.plane_fix_min_area_m2) continue;
      const Eigen::Vector3d nb = r.normal.normalized();
      if (!nb.allFinite() || nb.head<2>().norm() < min_horizontal) continue;
      const Eigen::Isometry3d T_world_base = estimate();
      int m = -1;
      for (int k = 0; k < static_cast<int>(ex.drawing_.members.size()) && m < 0; ++k)
        if (k != standing && member_at(ex.drawing_, T_world_base * r.centroid, loose_tolerance(k)) == k) m = k;
      if (m < 0 || !within_loose_tilt(m, T_world_base.linear() * nb)) continue;
      const control::Pose2 q = odometry.pose();
      const Eigen::Isometry3d T_plane_member = T_world_surface.inverse() * ex.drawing_.members[m].T_world_member;
      const Eigen::Vector3d n = T_plane_member.linear().col(2);
      if (n.head<2>().norm() < min_horizontal) continue;
      const auto Rz = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
      Eigen::Vector3d seen = Rz(q.phi) * nb;  // the measured normal in the odometry's plane, by the estimate
      if (seen.dot(n) < 0) seen = -seen;
      // Seen too obliquely (the wall beside the robot in a turn), a plane's fit is off by degrees.
      if (std::abs(nb.dot((r.centroid - T_base_camera.translation()).normalized())) < std::cos(p.plane_fix_max_incidence_deg * std::numbers::pi / 180))
        continue;
      const double phi = control::wrap_angle(q.phi + std::atan2(n.y(), n.x()) - std::atan2(seen.y(), seen.x()));
      // The centroid on the drawn plane: g(x, y, phi) = n . (Rz(phi) c + (x, y, 0)) - n . o = 0, linearised
      // at the estimate. Its row couples the heading (the centroid's lever about the base) with the
      // position along n, so a heading error is not taken for a distance.
      const Eigen::Vector3d c = Rz(q.phi) * r.centroid;
      const double g = n.dot(c + Eigen::Vector3d(q.x, q.y, 0.0)) - n.dot(T_plane_member.translation());
      const Eigen::Vector3d row(n.x(), n.y(), n.dot(Eigen::Vector3d::UnitZ().cross(c)));
      // One pose that both rows measure: the heading phi, and a position that puts the centroid on the
      // drawn plane with that heading (row . (measured - q) = -g).
      const double shift = (-g - row.z() * control::wrap_angle(phi - q.phi)) / n.head<2>().squaredNorm();
      const control::Pose2 measured{q.x + shift * n.x(), q.y + shift * n.y(), phi};
      odometry.correct_along(measured, {Eigen::Vector3d::UnitZ(), row}, {p.plane_fix_sigma_rad, p.plane_fix_sigma_m});
      const control::Pose2 after = odometry.pose();
      if (report().plane_fixes++ == 0 || std::hypot(after.x - q.x, after.y - q.y) > 0.01)
        event(fmt::format("plane fix: '{}' ({:.2f} m^2 in view) moved the estimate {:.1f} mm, {:.2f} deg", ex.drawing_.members[m].name,
                          r.area_m2, 1e3 * std::hypot(after.x - q.x, after.y - q.y), (after.phi - q.phi) * 180 / std::numbers::pi));
    }
  }

  // ---- one camera frame: localise, perceive, inspect ----
  const perception::Decision& look() {
    auto t0 = Clock::now();
    hal::DepthFrame f = body.camera->capture();
    report().capture_ms += ms_since(t0);
    ++report().frames;
    f.T_base_camera = report().camera_mount_correction * f.T_base_camera;
    T_base_camera = f.T_base_camera;
    marker_fix(f.rgb, f.T_base_camera);
    edge_fix(f);
    t0 = Clock::now();
    last = perception.perceive(f.cloud, f.T_base_camera);
    have_decision = true;
    report().perception_ms += ms_since(t0);
    calibrate_mount(last);
    plane_fix(last);
    inspect(f);
    return last;
  }

  // The camera's mount as calibrated can be off by tenths of a degree (docs/simulation.md), which
  // tilts every surface it measures, the landing's with it. The robot looks only while its sole stands
  // on a surface, so that surface as perceived must be the base plane: z = base_height, normal +z.
  // Each frame that finds it (the standing surface) moves the correction towards what would make it
  // so, by 1/k of the way on the k-th frame up to mount_calibration_frames (a running mean), then by
  // 1/mount_calibration_frames. A plane fixes the mount's roll, pitch and height; its yaw and
  // in-plane offset stay as calibrated.
  void calibrate_mount(const perception::Decision& d) {
    if (p.mount_calibration_frames <= 0) return;
    for (const perception::SurfaceReport& r : d.surfaces) {
      if (!r.standing) continue;
      const Eigen::Vector3d n = r.normal.normalized();
      if (n.z() <= 0.5) return;
      const double height = n.dot(r.centroid) / n.z() - p.perception.base_height;  // of the plane above the base origin
      int& k = report().mount_calibration_frames;
      const bool last_of_the_mean = k + 1 == p.mount_calibration_frames;
      k = std::min(k + 1, p.mount_calibration_frames);
      const double w = 1.0 / k;
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.linear() = Eigen::Quaterniond::Identity().slerp(w, Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ())).toRotationMatrix();
      step.translation().z() = -w * height;
      Eigen::Isometry3d& c = report().camera_mount_correction;
      c = step * c;
      if (last_of_the_mean)
        event(fmt::format("camera mount calibrated on the standing surface over {} frames: tilted {:.2f} deg, raised {:+.1f} mm", k,
                          Eigen::AngleAxisd(c.linear()).angle() * 180 / std::numbers::pi, 1e3 * c.translation().z()));
      return;
    }
  }

  // The camera pose through which a frame's mask is laid on member m: the estimate, moved
  // (camera_on_face) so that the plane most of the member's pixels lie on, as measured, lies on
  // the drawn face. The depth knows the camera's distance to the steel and its tilt against it better
  // than the odometry does: a centimetre of the estimate along the wall's normal, seen from the floor
  // at 45 deg, would otherwise lay the wall's rust a centimetre up or down it. What the plane does not
  // fix (along it, and about its normal) stays the estimate's.
  Eigen::Isometry3d on_measured_plane(int m, const Eigen::Isometry3d& T_world_camera, const std::vector<perception::Surface>& planes,
                                      const int* hits, const Eigen::Vector3d* sums) const {
    if (!p.map_on_measured_planes || planes.empty()) return T_world_camera;
    const std::size_t k = static_cast<std::size_t>(std::max_element(hits, hits + planes.size()) - hits);
    if (hits[k] == 0) return T_world_camera;
    const Eigen::Vector3d mean = sums[k] / hits[k];  // onto the measured plane
    const Eigen::Vector3d on_plane = mean - planes[k].normal * planes[k].normal.dot(mean - planes[k].centroid);
    return camera_on_face(T_world_camera, ex.drawing_.members[m].T_world_member, on_plane, planes[k].normal,
                          p.map_plane_max_tilt_deg * std::numbers::pi / 180)
        .value_or(T_world_camera);
  }

  // The CNN's defect mask laid on each drawn member the frame sees: pixels whose depth point lies on a
  // perceived plane and, through the estimate, on that member's drawn face.
  void inspect(const hal::DepthFrame& f) {
    if (!segmenter || f.cloud.width != p.camera.width || f.cloud.height != p.camera.height) return;
    const auto t0 = Clock::now();
    const core::CameraIntrinsics K = halved(p.camera);
    const Eigen::Isometry3d T_world_camera = estimate() * f.T_base_camera;
    const std::vector<perception::Surface>& planes = perception.surfaces();
    const int n_members = static_cast<int>(ex.drawing_.members.size());
    std::vector<inspection::Mask> on(n_members);
    std::vector<int> hits(n_members, 0);
    // Per member and plane: how many of its pixels lie on that plane, and their sum (camera frame).
    const std::size_t n_planes = planes.size();
    std::vector<int> plane_hits(n_members * n_planes, 0);
    std::vector<Eigen::Vector3d> plane_sum(n_members * n_planes, Eigen::Vector3d::Zero());
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const Eigen::Vector3d pc = f.cloud.at(2 * u, 2 * v).cast<double>();
        if (!pc.allFinite() || pc.norm() > p.inspect_range_m) continue;
        std::size_t on_plane = n_planes;
        for (std::size_t k = 0; k < n_planes; ++k)
          if (std::abs(planes[k].normal.dot(pc - planes[k].centroid)) < p.plane_tolerance_m) {
            on_plane = k;
            break;
          }
        if (on_plane == n_planes) continue;
        const int m = member_at(ex.drawing_, T_world_camera * pc, p.member_tolerance_m);
        if (m < 0) continue;
        if (on[m].data.empty()) on[m] = inspection::Mask(K.width, K.height);
        on[m].at(u, v) = 255;
        ++hits[m];
        ++plane_hits[m * n_planes + on_plane];
        plane_sum[m * n_planes + on_plane] += pc;
      }
    std::optional<inspection::Mask> defect;
    // Each frame's votes weigh by how well the estimate knows where it looks: a frame taken just
    // after a fix outweighs one from late in a survey turn where they see the same cells.
    const auto [sigma_xy, sigma_phi] = pose_sigmas();
    const inspection::PoseUncertainty uncertainty{p.weigh_map_votes ? sigma_xy : 0.0, p.weigh_map_votes ? sigma_phi : 0.0};
    for (int m = 0; m < n_members; ++m) {
      if (hits[m] < 200) continue;
      if (!defect) defect = segmenter->segment(half(f.rgb));
      MemberInspection& mi = report().members[m];
      if (!mi.map) {
        const DrawnMember& dm = ex.drawing_.members[m];
        const Eigen::AlignedBox2d box = dm.face.bounds();
        inspection::SurfaceGrid g;
        g.T_world_surface = dm.T_world_member;
        g.cell = p.map_cell_m;
        g.origin = box.min();
        g.cols = std::max(1, static_cast<int>(std::ceil(box.sizes().x() / g.cell)));
        g.rows = std::max(1, static_cast<int>(std::ceil(box.sizes().y() / g.cell)));
        mi.map = std::make_shared<inspection::DefectMap>(g);
      }
      mi.map->add(*defect, K, on_measured_plane(m, T_world_camera, planes, &plane_hits[m * n_planes], &plane_sum[m * n_planes]), &on[m],
                  uncertainty);
      ++mi.frames;
    }
    report().cnn_ms += ms_since(t0);
  }

  // ---- the hal steps of a jump ----
  bool magnet(Foot f, MagnetMode mode) {
    body.magnets->command(f, mode);
    const MagnetStatus want = status_for(mode);
    const double end = now() + p.magnet_timeout_s;
    while (alive) {
      const hal::MagnetReading r = body.magnets->read(f);
      if (r.status == want) return true;
      if (r.status == MagnetStatus::fault) {
        hold(fault_text(f, r));
        return false;
      }
      if (now() >= end) {
        event(fmt::format("{} magnets did not reach {} within {:.1f} s (status {})", hal::to_string(f), control::to_string(mode),
                          p.magnet_timeout_s, control::to_string(r.status)));
        return false;
      }
      wait(0.01);
    }
    return false;
  }
  // A segment is planned from where the plan left the arm, but the guarded touch-down, the seat and
  // the relaxed chain leave it elsewhere (0.9 deg on a joint in generated seed 2; up to 13 deg in
  // seeds 1-200, with the foot a few millimetres from its planned pose). Starting
  // the servos at the plan's first sample would jerk the foot that stands on the steel along it and
  // pull the other off its magnets, so the offset from the measured angles is faded out over the
  // segment: it starts where the arm is and ends where the plan ends.
  //
  // With a `guarded` foot (the swing foot coming down on the steel), the segment's last part (where its
  // sole is within the plan's stand-off of its end, and a little more) stops where either of that
  // foot's sensors reads the sole within approach_stop_m of the steel: steel nearer than planned
  // would otherwise be pressed into by the arm's servos, prying the standing foot off its own.
  bool follow(const std::string& name, const planning::TimedTrajectory& t, std::optional<Foot> guarded = {}) {
    hal::JointTrajectory anchored{t.t, t.q};
    double armed_at = std::numeric_limits<double>::infinity();  // s into the segment
    const kinematics::SerialChain* chain = guarded ? &chain_to(*guarded) : nullptr;
    const Eigen::Isometry3d end_pose = chain && !t.q.empty() ? chain->forward(t.q.back()) : Eigen::Isometry3d::Identity();
    if (chain && !t.q.empty()) {
      constexpr double kArmingMargin = 0.005;  // m beyond the plan's stand-off where the guard is armed
      const double near = p.jump.landing.plan.standoff + kArmingMargin;
      armed_at = t.t.back();
      for (std::size_t i = t.q.size(); i-- > 0;) {
        if ((end_pose.inverse() * chain->forward(t.q[i])).translation().norm() > near) break;
        armed_at = t.t[i] - t.t.front();
      }
    }
    if (!t.q.empty()) {
      const kinematics::JointVector offset = body.arm->joint_angles() - t.q.front();
      const double T = t.t.back() - t.t.front();
      for (std::size_t i = 0; i < t.q.size(); ++i) anchored.q[i] += offset * (T > 0 ? 1.0 - (t.t[i] - t.t.front()) / T : 0.0);
      int j = 0;
      if (offset.cwiseAbs().maxCoeff(&j) > 0.1 * std::numbers::pi / 180)
        event(fmt::format("{} starts {:.2f} deg (j{}) from its plan's first sample: faded out over it", name, offset[j] * 180 / std::numbers::pi, j + 1));
    }
    body.arm->follow(anchored);
    const double start = now();
    const double end = start + (t.t.empty() ? 0.0 : t.t.back()) + 3.0;
    while (alive && body.arm->moving()) {
      if (now() >= end) {
        event(fmt::format("the arm did not finish {} in time", name));
        return false;
      }
      if (!wait(0.01) || !magnets_healthy()) return false;
      if (now() - start >= armed_at && sole_within(*guarded, p.approach_stop_m)) {
        const kinematics::JointVector q = body.arm->joint_angles();
        body.arm->set_target(q);
        const double short_mm = 1e3 * (end_pose.inverse() * chain->forward(q)).translation().norm();
        event(fmt::format("{} of {} stopped by its sensors, {:.1f} mm before its planned end", name, hal::to_string(*guarded), short_mm));
        const double settle = now() + 1.0;
        while (alive && body.arm->moving() && now() < settle) wait(0.01);
        return alive;
      }
    }
    return alive;
  }
  // The arm's chain from the standing foot to the swing foot `swing`.
  const kinematics::SerialChain& chain_to(Foot swing) const { return swing == Foot::b ? robot.a_to_b : robot.b_to_a; }
  // Either distance sensor of the foot reads its sole within `d` of the steel.
  bool sole_within(Foot f, double d) const {
    const hal::MagnetReading r = body.magnets->read(f);
    for (const double g : {r.gaps.gap_left_m, r.gaps.gap_right_m})
      if (std::isfinite(g) && g - p.released_gap_m <= d) return true;
    return false;
  }
  // The plan puts the swing foot on the plane as perceived and localised; the last millimetres and the
  // last tenths of a degree come from its own two distance sensors (a guarded move). While they read
  // its sole off the steel or tilted (left and right differ), the foot is moved along its normal by
  // what they read and turned about its x axis by their difference over their spacing. While neither
  // sees steel (farther than planned) it creeps along its normal by guard_creep_m, and while one only
  // does, no farther than that one allows. guard_max_m in all. False, with an event, when the sole is
  // not brought down on the steel and level: its array is then not lowered onto nothing.
  bool guarded_touchdown(Foot swing) {
    const kinematics::SerialChain& chain = chain_to(swing);
    // A local move from where the arm is: the first descent from the measured angles finds it, so
    // the restarts are few (reach_ik_attempts) and no solve nears the solver's wall-clock safety net
    // (500 restarts next to a joint limit took over its 1 s under the sanitizers on a busy machine).
    const kinematics::IkSolver ik(chain, reach_ik_params(p));
    double moved = 0.0;
    std::string stopped = "out of steps";
    wait(p.guard_settle_s);
    const int creeps = static_cast<int>(std::ceil(p.guard_max_m / p.guard_creep_m));
    for (int k = 0; k < 8 + creeps && alive; ++k) {
      const hal::MagnetReading r = body.magnets->read(swing);
      const double l = r.gaps.gap_left_m, rr = r.gaps.gap_right_m;
      const double room = std::max(0.0, p.guard_max_m - moved);
      double step = 0.0, tilt = 0.0;
      if (std::isfinite(l) && std::isfinite(rr)) {
        const double off = 0.5 * (l + rr) - p.released_gap_m;  // sole above the steel (m)
        tilt = std::atan2(l - rr, p.sensor_spacing_m);        // rad, left side higher
        if (off <= p.touch_tolerance_m && std::abs(l - rr) <= p.level_tolerance_m && (k > 0 || off <= 0.0)) {
          if (k > 0) event(fmt::format("guarded touch-down of {}: moved {:.1f} mm along its normal, levelled to {:.2f} mm", hal::to_string(swing),
                                       1e3 * moved, 1e3 * (l - rr)));
          return true;
        }
        // To just above the steel: an arm pressing the sole into the steel's soft contact would leave
        // the array's face short of it.
        step = std::clamp(off - p.standoff_m, 0.0, room);
      } else {
        // Beyond the sensors' range on one side or both: along the normal without turning, by a creep
        // step, and no nearer to the steel than the side that sees it allows.
        step = std::min(p.guard_creep_m, room);
        if (std::isfinite(l) || std::isfinite(rr)) step = std::min(step, (std::isfinite(l) ? l : rr) - p.released_gap_m - p.standoff_m);
        if (step <= 0.0) {
          stopped = room <= 0.0 ? "moved as far as it may" : "one sensor sees no steel and the other's side is down";
          break;
        }
      }
      const kinematics::JointVector q = body.arm->joint_angles();
      const Eigen::Isometry3d T = chain.forward(q) * Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()) * Eigen::Translation3d(0, 0, -step);
      // Next to a joint limit the solver may stop short of its 10 um acceptance: a pose the sensors
      // cannot tell from the target is good enough, and so is one less than half the step from it
      // (the sole comes nearer the steel, and the next reading corrects the rest). Without that,
      // generated seeds 41, 69 and 107 (plane fixes on) left foot A 2.2 mm above the wall, the
      // closest pose 0.32-0.36 mm from a 2 mm step, and its array stalled on the way down (a hold).
      const kinematics::IkResult sol = ik.solve(T, q);
      const bool close = sol.error.position <= std::max(p.touch_tolerance_m, 0.5 * step) &&
                         sol.error.rotation <= p.level_tolerance_m / p.sensor_spacing_m;
      if (sol.status != kinematics::IkStatus::ok && !close) {
        stopped = "the arm cannot move it there: " + sol.reason;
        break;
      }
      body.arm->set_target(sol.q);
      const double end = now() + 2.0;
      while (alive && body.arm->moving() && now() < end) wait(0.01);
      wait(p.guard_settle_s);
      moved += step;
      if (moved >= p.guard_max_m && step == 0.0 && std::abs(tilt) < 1e-4) {
        stopped = "moved as far as it may";
        break;
      }
    }
    const hal::MagnetReading r = body.magnets->read(swing);
    event(fmt::format("guarded touch-down of {}: its sensors still read {:.2f} / {:.2f} mm after moving {:.1f} mm ({})", hal::to_string(swing),
                      1e3 * r.gaps.gap_left_m, 1e3 * r.gaps.gap_right_m, 1e3 * moved, stopped));
    return false;
  }

  // The swing foot's array engages with its pitch joint limited to seat_torque_nm: the end of the
  // sole that touches first becomes the pivot and the magnets' pull turns the sole flat, as a
  // compliant wrist would. Once touched (or not), the joint holds where it is at full torque.
  bool seat(Foot swing) {
    const int joint = swing == Foot::b ? 5 : 0;  // j6 and j1: the pitch (y) joints next to foot B and foot A
    body.arm->set_torque_limit(joint, p.seat_torque_nm);
    const bool ok = magnet(swing, MagnetMode::touched);
    body.arm->set_target(body.arm->joint_angles());
    body.arm->set_torque_limit(joint, std::numeric_limits<double>::infinity());
    return ok;
  }

  // Both feet touched, the arm closes a chain between them: its servos, each holding its own target,
  // strain against one another and can tilt a sole off its magnets. Limited to relax_torque_nm for
  // relax_s they let go of that strain; then each holds where it is, at full torque.
  void relax_chain() {
    for (int j = 0; j < 6; ++j) body.arm->set_torque_limit(j, p.relax_torque_nm);
    wait(p.relax_s);
    body.arm->set_target(body.arm->joint_angles());
    for (int j = 0; j < 6; ++j) body.arm->set_torque_limit(j, std::numeric_limits<double>::infinity());
    wait(0.1);
  }

  static planning::TimedTrajectory reversed(const planning::TimedTrajectory& t) {
    planning::TimedTrajectory r;
    const double T = t.t.empty() ? 0.0 : t.t.back();
    for (std::size_t i = t.t.size(); i-- > 0;) r.t.push_back(T - t.t[i]), r.q.push_back(t.q[i]);
    return r;
  }

  // True when a footprint at T_world_foot lies on member m's drawn face (nine points within tolerance).
  bool footprint_on(int m, const Eigen::Isometry3d& T_world_foot, double margin = 0.0) const {
    const DrawnMember& dm = ex.drawing_.members[m];
    const double hl = 0.5 * p.jump.footprint_length + margin, hw = 0.5 * p.jump.footprint_width + margin;
    for (double a : {-1.0, 0.0, 1.0})
      for (double b : {-1.0, 0.0, 1.0}) {
        const Eigen::Vector3d q = member_inverse[m] * (T_world_foot * Eigen::Vector3d(a * hl, b * hw, 0));
        if (std::abs(q.z()) > p.member_tolerance_m || !dm.face.contains(q.head<2>())) return false;
      }
    return true;
  }

  // Landings for foot B on `target` (drawing index), in the world frame (T_world_footB) so that they
  // hold after the robot moves closer, best first. First perception's supported placements on that
  // member (Algorithm 2 and ours), each at four yaws about its normal; then, because the camera looks
  // down ahead and sees little of a wall, placements on the perceived plane of that member over the
  // rest of its drawn face (the plane measured, its extent from the drawing: the contact check of both
  // sensors confirms them on landing). Each must leave the follower's footprint on the member; those
  // taking the follower farthest from where foot A stands (progress) come first.
  std::vector<planning::LandingCandidate> landing_candidates(int target) {
    const Eigen::Isometry3d T_world_base = estimate();
    std::vector<perception::Landing> seen;
    if (last.target) seen.push_back(*last.target);
    for (const auto& c : last.candidates) seen.push_back(c);
    struct Scored {
      Eigen::Isometry3d T_world_b;
      double score;
    };
    std::vector<Scored> from_perception, from_drawing;
    int off = 0, no_follower = 0;
    const Eigen::Isometry3d follower = p.jump.mobile.inverse();
    // Placements only the drawing vouches for keep drawn_margin_m from its edges (as-built and
    // localisation errors); perception's own were checked against the points it saw.
    auto consider = [&](const Eigen::Isometry3d& T_world_b, std::vector<Scored>& into) {
      const double margin = &into == &from_drawing ? p.drawn_margin_m : 0.0;
      if (!footprint_on(target, T_world_b, margin)) return ++off, void();
      const Eigen::Isometry3d T_world_follower = T_world_b * follower;
      if (!footprint_on(target, T_world_follower, p.drawn_margin_m)) return ++no_follower, void();
      into.push_back({T_world_b, (T_world_follower.translation() - T_world_base.translation()).norm()});
    };
    std::optional<Eigen::Isometry3d> plane;  // a point and normal (z) of the target's perceived plane, world
    for (const auto& l : seen) {
      const Eigen::Isometry3d T_world_l = T_world_base * l.pose;
      if (member_at(ex.drawing_, T_world_l.translation(), p.member_tolerance_m) != target) continue;
      if (!plane) plane = T_world_l;
      for (int k = 0; k < 4; ++k) consider(yawed(T_world_l, k * std::numbers::pi / 2), from_perception);
    }
    if (!plane)
      for (const auto& sr : last.surfaces) {
        const Eigen::Vector3d c = T_world_base * sr.centroid;
        if (member_at(ex.drawing_, c, p.member_tolerance_m) != target) continue;
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), T_world_base.linear() * sr.normal).toRotationMatrix();
        T.translation() = c;
        plane = T;
        break;
      }
    if (plane) {
      // The drawn member moved onto the perceived plane, then a grid of placements over its face.
      const DrawnMember& dm = ex.drawing_.members[target];
      const Eigen::Isometry3d T_reg = onto_plane(dm.T_world_member, plane->translation(), plane->linear().col(2)) * dm.T_world_member;
      const Eigen::AlignedBox2d box = dm.face.bounds();
      for (double u = box.min().x(); u <= box.max().x(); u += p.candidate_step_m)
        for (double v = box.min().y(); v <= box.max().y(); v += p.candidate_step_m)
          for (int k = 0; k < 4; ++k)
            consider(T_reg * Eigen::Translation3d(u, v, 0) * Eigen::AngleAxisd(k * std::numbers::pi / 2, Eigen::Vector3d::UnitZ()), from_drawing);
    }
    auto by_progress = [](const Scored& a, const Scored& b) { return a.score > b.score; };
    std::stable_sort(from_perception.begin(), from_perception.end(), by_progress);
    std::stable_sort(from_drawing.begin(), from_drawing.end(), by_progress);
    candidate_note = fmt::format("{} placements seen, {} on '{}' kept; {} more on its perceived plane over the drawn face; {} off the face, {} "
                                 "leave no room for the follower{}",
                                 seen.size(), from_perception.size(), ex.drawing_.members[target].name, from_drawing.size(), off, no_follower,
                                 plane ? "" : "; its plane is not in view");
    std::vector<planning::LandingCandidate> out;
    for (const auto* list : {&from_perception, &from_drawing})
      for (const auto& c : *list) out.push_back({c.T_world_b, ex.drawing_.members[target].name});
    return out;
  }

  // One inch-worm jump onto `target_member` through the hal. Returns true when the robot stands in
  // the mobile configuration on the new member; a failed contact retreats and re-plans without that
  // candidate; nothing is released before the other foot reports touched.
  bool jump(int from_member, int target_member, std::vector<planning::LandingCandidate> world_candidates) {
    {
      const Eigen::Isometry3d T = estimate();
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& c : world_candidates) nearest = std::min(nearest, (T.inverse() * c.pose.translation()).head<2>().norm());
      enter(Mode::inchworm, fmt::format("inch-worm towards '{}' from ({:.3f}, {:.3f}): {} landings, the nearest {:.2f} m away",
                                        ex.drawing_.members[target_member].name, T.translation().x(), T.translation().y(), world_candidates.size(), nearest));
    }
    JumpRecord rec;
    rec.t_start = now();
    rec.from = from_member >= 0 ? ex.drawing_.members[from_member].name : "";
    rec.to = ex.drawing_.members[target_member].name;
    rec.T_world_a_before = estimate();
    std::vector<planning::LandingCandidate> candidates;
    for (const auto& c : world_candidates) candidates.push_back({estimate().inverse() * c.pose, c.surface});
    auto finish = [&](bool ok, const std::string& status, const std::string& reason) {
      rec.succeeded = ok;
      rec.status = status;
      rec.reason = reason;
      rec.t_end = now();
      report().jumps.push_back(rec);
      if (!ok) event("jump failed: " + reason);
      return ok;
    };
    const std::string standing = from_member >= 0 ? ex.drawing_.members[from_member].name : "";
    for (int attempt = 0; attempt <= p.jump.max_retries && alive && !faulted; ++attempt) {
      if (candidates.empty()) return finish(false, "no_landing", fmt::format("no landing candidate on '{}' in view ({})", rec.to, candidate_note));
      const auto t0 = Clock::now();
      // The drawn meshes in the base frame (foot A's), the standing member on foot A's sole plane and
      // the target on the plane through (p, n).
      auto environment = [&](const Eigen::Vector3d& p_target, const Eigen::Vector3d& n_target) {
        std::vector<planning::Mesh> env = environment_in(ex.drawing_, estimate());
        const Eigen::Isometry3d T_base_world = estimate().inverse();
        if (from_member >= 0)
          register_to_plane(env[from_member], T_base_world * ex.drawing_.members[from_member].T_world_member, Eigen::Vector3d::Zero(),
                            Eigen::Vector3d::UnitZ());
        register_to_plane(env[target_member], T_base_world * ex.drawing_.members[target_member].T_world_member, p_target, n_target);
        return env;
      };
      const std::vector<planning::Mesh> env = environment(candidates.front().pose.translation(), candidates.front().pose.linear().col(2));
      const planning::JumpExecution plan = planning::execute_jump(robot, env, standing, candidates, p.jump, {}, p.seed + attempt);
      report().planning_ms += ms_since(t0);
      if (!plan) {
        std::string why = plan.report.empty() ? plan.landing.reason : plan.report;
        return finish(false, planning::to_string(plan.status), "the jump could not be planned: " + why);
      }
      auto segment = [&](const std::string& name) -> const planning::TimedTrajectory* {
        for (const auto& s : plan.segments)
          if (s.name == name) return &s.trajectory;
        return nullptr;
      };
      const planning::TimedTrajectory *conv = segment("to_convenient"), *to = segment("to_target"), *approach = segment("approach"),
                                      *follower = segment("follower");
      if (!conv || !to || !approach || !follower) return finish(false, "no_plan", "the jump's plan lacks a segment");
      const Eigen::Vector3d at = estimate() * candidates[plan.landed].pose.translation();
      // No wall time in the event: events are the same at any load (the time is in the report's wall_ms_by_part).
      event(fmt::format("planned: candidate {} of {} on '{}', foot B to ({:.3f}, {:.3f}, {:.3f}) in the world", plan.landed,
                        candidates.size(), candidates[plan.landed].surface, at.x(), at.y(), at.z()));
      // Touch the standing array; only then release the swing foot.
      if (!magnet(Foot::a, MagnetMode::touched)) return finish(false, "standing_not_touched", "foot A's array did not report touched");
      if (!magnet(Foot::b, MagnetMode::released)) return finish(false, "swing_not_released", "foot B's array did not lift");
      if (!follow("to_convenient", *conv) || !follow("to_target", *to) || !follow("approach", *approach, Foot::b))
        return finish(false, "motion", faulted ? report().reason : "the arm did not complete the landing motion");
      if (!guarded_touchdown(Foot::b) || !seat(Foot::b)) {
        if (faulted || !alive) return finish(false, "contact", "foot B's contact failed: " + report().reason);
        // Contact not confirmed by both sensors: lift it, go back the way it came, re-plan without it.
        event("foot B's contact not confirmed: retreating to the mobile configuration");
        if (!magnet(Foot::b, MagnetMode::released) || !follow("retreat", reversed(*approach)) || !follow("retreat", reversed(*to)) ||
            !follow("retreat", reversed(*conv)) || !magnet(Foot::b, MagnetMode::untouched))
          return finish(false, "retreat", "the retreat after a failed contact did not complete");
        candidates.erase(candidates.begin() + plan.landed);
        continue;
      }
      const kinematics::JointVector q_land = body.arm->joint_angles();  // as seated
      rec.T_world_b_landed = estimate() * robot.a_to_b.forward(q_land);
      event("foot B touched: both sensors confirm the contact");
      relax_chain();
      // The follower planned again from the arm as seated, foot B where its sensors put it: the plan
      // made before the flight starts where the landing was planned, up to degrees away, and the
      // offset faded out over it is a path no collision check has seen. Only when no plan is found
      // from here does the planned follower run, faded.
      const kinematics::JointVector q_seated = body.arm->joint_angles();
      const Eigen::Isometry3d T_ab = robot.a_to_b.forward(q_seated);
      const auto t1 = Clock::now();
      const planning::FollowerPlan again = planning::plan_follower(robot, environment(T_ab.translation(), T_ab.linear().col(2)), T_ab, standing,
                                                                   candidates[plan.landed].surface, q_seated, p.jump, p.seed + 7919 * (attempt + 1));
      report().planning_ms += ms_since(t1);
      const planning::JumpPlanParams& pp = p.jump.landing.plan;
      const planning::TimedTrajectory replanned =
          again ? planning::time_parameterise(again.path, pp.max_velocity, pp.max_acceleration, pp.sample_period) : planning::TimedTrajectory{};
      event(again ? fmt::format("the follower re-planned from the seated configuration, foot A lifted {:.0f} mm off '{}'{}", 1e3 * again.lift_m, standing,
                                again.lift_m < pp.standoff - 1e-9 ? " (a joint limit stops the lift there)" : "")
                  : "the follower could not be re-planned from the seated configuration (" + again.reason + "): the planned one, faded");
      if (!magnet(Foot::a, MagnetMode::released)) return finish(false, "standing_not_released", "foot A's array did not lift");
      if (!follow("follower", again ? replanned : *follower, Foot::a)) return finish(false, "motion", "the follower did not complete");
      guarded_touchdown(Foot::a);  // short of the steel, the seat below finds no contact and holds (foot B stays touched)
      if (!seat(Foot::a)) return finish(false, "contact", "foot A's contact after the follower failed");
      const kinematics::JointVector q_follow = body.arm->joint_angles();
      const Eigen::Isometry3d T_world_a = rec.T_world_b_landed * robot.b_to_a.forward(q_follow);
      if (!magnet(Foot::a, MagnetMode::untouched) || !magnet(Foot::b, MagnetMode::untouched))
        return finish(false, "to_mobile", "the arrays did not return to untouched");
      // The landing is where the estimate before the jump and the measured joint angles put it: its
      // heading error turns the jump's length into position error, and the seat adds its own. Until
      // 2026-12-22 it was taken as known to 0.1 mm (two_slabs seed 1: 25 mm off on the wall).
      const auto [sxy, sphi] = pose_sigmas();
      const double lever = (T_world_a.translation() - estimate().translation()).norm();
      rebase(T_world_a, std::sqrt(sxy * sxy + lever * lever * sphi * sphi + p.seat_sigma_m * p.seat_sigma_m), sphi);
      rec.T_world_a_after = T_world_a;
      return finish(true, "jumped", "");
    }
    return finish(false, faulted ? "fault_hold" : "retries", faulted ? report().reason : "every retry failed");
  }

  // Landings kept in the world since they were seen moved onto the target's plane as the last frame
  // measures it: its normal and distance, relative to the robot now, carry no odometry drift since
  // (a heading error of one degree would tilt the landing foot by as much).
  // A plane seen at its true distance lies off its drawn one by the estimate's error along its normal:
  // after a survey turn that is 2-3 cm, as much as member_tolerance_m. So the target's plane may lie
  // off by fresh_plane_sigmas of the estimate along its normal more, its normal near the drawn one.
  bool onto_fresh_plane(int target, std::vector<planning::LandingCandidate>& candidates) {
    const Eigen::Isometry3d T_world_base = estimate();
    const double tol = loose_tolerance(target);
    auto on_target = [&](const perception::SurfaceReport& sr, bool loose) {
      const Eigen::Vector3d c = T_world_base * sr.centroid;
      if (!loose) return member_at(ex.drawing_, c, p.member_tolerance_m) == target;
      return within_loose_tilt(target, T_world_base.linear() * sr.normal) && member_at(ex.drawing_, c, tol) == target;
    };
    const perception::SurfaceReport* seen = nullptr;  // within member_tolerance_m first, as before
    for (bool loose : {false, true})
      for (const auto& sr : last.surfaces)
        if (!seen && on_target(sr, loose)) seen = &sr;
    if (!seen) return false;
    const Eigen::Vector3d c = T_world_base * seen->centroid, n = T_world_base.linear() * seen->normal;
    const double off = std::abs((ex.drawing_.members[target].T_world_member.inverse() * c).z());
    if (off > p.member_tolerance_m)
      event(fmt::format("'{}' seen {:.1f} mm off its drawn plane, within {:.1f} mm ({:.0f} sigmas of the estimate along its normal)",
                        ex.drawing_.members[target].name, 1e3 * off, 1e3 * tol, p.fresh_plane_sigmas));
    double turned = 0.0, shifted = 0.0;
    for (auto& l : candidates) {
      const Eigen::Isometry3d before = l.pose;
      l.pose = onto_plane(l.pose, c, n.dot(l.pose.linear().col(2)) < 0 ? -n : n) * l.pose;
      turned = std::max(turned, Eigen::AngleAxisd(before.linear().transpose() * l.pose.linear()).angle());
      shifted = std::max(shifted, (l.pose.translation() - before.translation()).norm());
    }
    event(fmt::format("landings on '{}' moved onto its plane as seen now: up to {:.2f} deg and {:.1f} mm", ex.drawing_.members[target].name,
                      turned * 180 / std::numbers::pi, 1e3 * shifted));
    return true;
  }

  // ---- reach: which landings foot B can get to from where foot A stands ----
  // The landing choice's screen without its collision check: foot B's pose, its stand-off, and foot
  // A lifted off by the same height once foot B stands there (the follower's first move), each solved
  // within the joint limits (reach_ik_attempts restarts, seeded: the same answer at any load).
  bool within_reach(const Eigen::Isometry3d& T_world_a, const Eigen::Isometry3d& T_world_b) const {
    const Eigen::Isometry3d T = T_world_a.inverse() * T_world_b;
    if (T.translation().norm() > reach_radius) return false;
    const kinematics::IkResult at = reach_ik.solve(T, mobile_q);
    if (at.status != kinematics::IkStatus::ok) return false;
    const double h = p.jump.landing.plan.standoff;
    const Eigen::Isometry3d standoff = T * Eigen::Translation3d(0, 0, h), lifted_a = Eigen::Translation3d(0, 0, -h) * T;
    return reach_ik.solve(standoff, at.q).status == kinematics::IkStatus::ok && reach_ik.solve(lifted_a, at.q).status == kinematics::IkStatus::ok;
  }
  // How many of the landings (up to `enough`) are within reach from foot A at T_world_a.
  int count_within_reach(const Eigen::Isometry3d& T_world_a, const std::vector<planning::LandingCandidate>& landings, int enough) const {
    int n = 0;
    for (const auto& l : landings)
      if (n < enough && within_reach(T_world_a, l.pose)) ++n;
    return n;
  }
  // The landings for the landing choice: those within reach from where foot A stands now first, each
  // group in its order (best first), max_candidates in all. The choice screens and plans them in turn;
  // without this a list of the best landings may hold none that the arm can reach.
  std::vector<planning::LandingCandidate> reachable_first(const std::vector<planning::LandingCandidate>& landings, int& reachable) const {
    const Eigen::Isometry3d T = estimate();
    std::vector<planning::LandingCandidate> in, out;
    for (const auto& l : landings) {
      if (static_cast<int>(in.size()) >= p.max_candidates) break;
      (within_reach(T, l.pose) ? in : out).push_back(l);
    }
    reachable = static_cast<int>(in.size());
    for (const auto& l : out)
      if (static_cast<int>(in.size()) < p.max_candidates) in.push_back(l);
    return in;
  }
  // How far foot A drives on along its heading before the jump: of the stances every stance_step_m
  // from here to one step past where the best landing is reach_m ahead (within the lane that is
  // left), the nearest to that point from which at least min_reachable landings are within reach;
  // failing that, the one with the most.
  double choose_stance(int member, const std::vector<planning::LandingCandidate>& landings) {
    const Eigen::Isometry3d T0 = estimate();
    const double room = lane_length(member);
    const double ahead = (T0.inverse() * landings.front().pose).translation().x();
    const double nominal = ahead > p.reach_m + 0.01 ? std::clamp(ahead - p.reach_m, 0.0, room) : 0.0;
    // No farther on than one step past the nominal stance: closer, the camera no longer sees the
    // target's plane for the fresh frame before the jump.
    const double farthest = std::min(room, nominal + p.stance_step_m);
    std::vector<double> stances{nominal};
    for (double d = 0.0; d <= farthest + 1e-9; d += p.stance_step_m)
      if (std::abs(d - nominal) > 0.5 * p.stance_step_m) stances.push_back(d);
    std::stable_sort(stances.begin() + 1, stances.end(), [&](double a, double b) { return std::abs(a - nominal) < std::abs(b - nominal); });
    double best = nominal;
    int best_n = -1;
    for (double d : stances) {
      const int n = count_within_reach(T0 * Eigen::Translation3d(d, 0, 0), landings, p.min_reachable);
      if (n > best_n) best = d, best_n = n;
      if (n >= p.min_reachable) break;
    }
    event(fmt::format("stance: {:.2f} m on (the best landing {:.2f} m ahead; {}{} within reach from there)", best, ahead,
                      best_n >= p.min_reachable ? "at least " : "", best_n));
    return best;
  }

  // ---- mobile: one straight lane along the heading, to the drawn face's end or the perceived edge ----
  double lane_length(int member) const { return lane_length(member, estimate()); }
  double lane_length(int member, const Eigen::Isometry3d& T_world_a) const {
    const DrawnMember& m = ex.drawing_.members[member];
    const Eigen::Isometry3d T = member_inverse[member] * T_world_a;
    const Eigen::Vector2d o = T.translation().head<2>(), x = T.linear().col(0).head<2>().normalized(), y(-x.y(), x.x());
    const double half_l = 0.5 * p.jump.footprint_length + p.edge_clearance_m, half_w = 0.5 * p.jump.footprint_width;
    double s = 0.0;
    for (double t = 0.005; t < 5.0; t += 0.005) {
      const Eigen::Vector2d c = o + t * x;
      bool ok = true;
      for (double a : {-1.0, 0.0, 1.0})
        for (double b : {-1.0, 0.0, 1.0}) ok = ok && m.face.contains(c + a * half_l * x + b * half_w * y);
      if (!ok) break;
      s = t;
    }
    return s;
  }

  // Drives straight ahead by up to `distance` (m, within the drawn face), a frame every frame_every_m;
  // with `watch_edge`, stops at the first frame whose decision is not mobile (the surface ends ahead).
  bool drive_straight(int member, double distance, bool watch_edge, const std::string& why, bool frame_at_end = false) {
    const double length = std::min(distance, lane_length(member));
    if (length < 0.02) {
      event(fmt::format("no room to drive on '{}' ahead ({:.0f} mm)", ex.drawing_.members[member].name, 1e3 * std::max(0.0, length)));
      return true;
    }
    enter(Mode::mobile, fmt::format("{} of {:.2f} m on '{}', arrays untouched", why, length, ex.drawing_.members[member].name));
    const control::Pose2 q0 = odometry.pose();
    std::vector<Eigen::Vector2d> pts;
    for (double s = 0; s <= length + 1e-9; s += 0.005) pts.emplace_back(q0.x + s * std::cos(q0.phi), q0.y + s * std::sin(q0.phi));
    if (pts.size() < 2) return true;
    const control::Path path(pts);
    control::TrackingController ctl(path, control::Tracker::mixed_pid, p.tracking, p.drive);
    const double dt = 1.0 / p.control_rate_hz, t0 = now();
    control::Pose2 at_frame = q0;
    const double per_wheel = 1.0 / p.drive.wheel_radius;
    bool edge = false;
    // A fix (a marker, the edges) moves the estimate in a step; the tracker takes it over
    // fix_blend_s. A step straight into the tracker asks for a turn the skid cannot give (5 mm
    // across at the 3 cm lookahead: 1 rad/s), and the feet slip: generated seed 5 lost 45 mm along
    // its lane so, once its start was known to 5 mm (2026-12-22).
    Eigen::Vector3d blend = Eigen::Vector3d::Zero();  // the tracker's pose less the estimate (x, y, phi)
    const double fade = p.fix_blend_s > 0 ? std::exp(-dt / p.fix_blend_s) : 0.0;
    while (alive && !faulted) {
      if (!wait(dt)) break;
      odometry_step(dt);
      if (!magnets_healthy()) break;
      const control::Pose2 q = odometry.pose();
      if (ctl.done(q, now() - t0) || now() - t0 > p.tracking.timeout_s) break;
      blend *= fade;
      const control::Pose2 q_track{q.x + blend.x(), q.y + blend.y(), control::wrap_angle(q.phi + blend.z())};
      double vl = 0, vr = 0;
      ctl.step(q_track, now() - t0, dt, vl, vr);
      body.drive->command(Foot::a, vl * per_wheel, vr * per_wheel);
      body.drive->command(Foot::b, -vr * per_wheel, -vl * per_wheel);  // foot B faces backwards: its left wheel is on our right
      if (std::hypot(q.x - at_frame.x, q.y - at_frame.y) >= p.frame_every_m) {
        at_frame = q;
        // A landing in view ends the lane; `none` (the surface ends, nothing to land on seen yet)
        // does not: the drawn face still bounds the lane, and a closer view may show the landing.
        const bool inchworm = look().mode == perception::Mode::inchworm;
        const control::Pose2 fixed = odometry.pose();
        blend += Eigen::Vector3d(q.x - fixed.x, q.y - fixed.y, control::wrap_angle(q.phi - fixed.phi));
        if (inchworm && watch_edge) {
          edge = true;
          break;
        }
      }
    }
    body.drive->command(Foot::a, 0, 0);
    body.drive->command(Foot::b, 0, 0);
    const control::Pose2 q = odometry.pose();
    if (alive && !faulted) {
      if (p.still_updates) {
        settle(0.5);
      } else {
        wait(0.5);
        odometry_step(0.5);
      }
      event(fmt::format("{} ended after {:.3f} m ({})", why, std::hypot(q.x - q0.x, q.y - q0.y),
                        edge ? "perception: the standing surface ends ahead, a landing in view" : "its end"));
      // With frame_at_end, a frame where the drive ended unless one was taken within half a step of
      // it (a view's drive a hair short of a step would otherwise end unseen).
      if (frame_at_end && !edge && std::hypot(q.x - at_frame.x, q.y - at_frame.y) > 0.5 * p.frame_every_m) look();
    }
    return alive && !faulted;
  }

  // ---- mobile: turning in place ----
  // Foot A after a turn in place by `a` (rad) from the odometry pose q. The pair of feet (foot B is
  // |mobile.x| behind foot A) skid-steers about a point turn_pivot_offset_m from their midpoint, on
  // the inside of the turn (sense: +1 left, -1 right; 0: a's sign).
  control::Pose2 turned(const control::Pose2& q, double a, double sense = 0.0) const {
    const double side = sense != 0.0 ? sense : (a >= 0.0 ? 1.0 : -1.0);
    const Eigen::Vector2d c = midpoint(q) + side * p.turn_pivot_offset_m * Eigen::Vector2d(-std::sin(q.phi), std::cos(q.phi));
    const Eigen::Vector2d at = c + Eigen::Rotation2Dd(a) * (Eigen::Vector2d(q.x, q.y) - c);
    return {at.x(), at.y(), q.phi + a};
  }
  // The midpoint between the feet, near which a turn in place pivots, for foot A at q; and foot A's
  // pose for a midpoint and heading (foot A is half of |mobile.x| ahead of it).
  Eigen::Vector2d midpoint(const control::Pose2& q) const {
    const double half = -0.5 * p.jump.mobile.translation().x();
    return {q.x - half * std::cos(q.phi), q.y - half * std::sin(q.phi)};
  }
  control::Pose2 foot_a_at(const Eigen::Vector2d& mid, double phi) const {
    const double half = -0.5 * p.jump.mobile.translation().x();
    return {mid.x() + half * std::cos(phi), mid.y() + half * std::sin(phi), phi};
  }
  // Both feet's bodies over the drawn face (with turn_clearance_m) at every 5 degrees of the turn.
  bool turn_fits(int member, double dphi) const { return turn_fits(member, odometry.pose(), dphi); }
  bool turn_fits(int member, const control::Pose2& q0, double dphi) const {
    const DrawnMember& dm = ex.drawing_.members[member];
    const double hl = 0.5 * p.foot_body_length_m, hw = 0.5 * p.foot_body_width_m;
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(dphi) / (5 * std::numbers::pi / 180))));
    for (int k = 0; k <= steps; ++k) {
      const control::Pose2 q = turned(q0, dphi * k / steps);
      const Eigen::Isometry3d T_a = T_world_surface * Eigen::Translation3d(q.x, q.y, 0.0) * Eigen::AngleAxisd(q.phi, Eigen::Vector3d::UnitZ());
      for (const Eigen::Isometry3d& T : {T_a, Eigen::Isometry3d(T_a * p.jump.mobile)})
        for (double a : {-1.0, 1.0})
          for (double b : {-1.0, 1.0}) {
            const Eigen::Vector3d c = member_inverse[member] * (T * Eigen::Vector3d(a * hl, b * hw, 0));
            if (!dm.face.contains(c.head<2>()) || dm.face.distance_to_boundary(c.head<2>()) < p.turn_clearance_m) return false;
          }
    }
    return true;
  }
  // The displacement the turn's geometry gives from `before` to `done` rad turned since q0 (the
  // encoders see none of it); its uncertainty grows by turn_position_sigma_m over each radius-long
  // arc. Only the step is added, so that a fix during the turn (a marker, the edges) stays: until
  // 2026-12-18 the position was set to the geometry's from q0 at every step, and undid them.
  void follow_turn(const control::Pose2& q0, double done, double& before, double sense) {
    const control::Pose2 from = turned(q0, before, sense), to = turned(q0, done, sense);
    before = done;
    const double arc = std::hypot(to.x - from.x, to.y - from.y) / std::max(1e-3, -0.5 * p.jump.mobile.translation().x());
    odometry.move_by(to.x - from.x, to.y - from.y, p.turn_position_sigma_m * std::sqrt(arc));
  }
  // Turns in place by dphi (rad) on the gyro-fused heading, a frame every turn_frame_rad. The wheels'
  // encoders cannot see the skid, so the position follows the turn's geometry (turned) step by step;
  // the frames' marker and edge fixes correct what that misses.
  //
  // The skid turn settles within its first two seconds into one of a few steady rates (about 10.6,
  // 7 or 5 deg/s on the simulated robot), and the slowest is the one that walks: its pivot sits
  // 8-9 cm to the side of the feet's midpoint, so the pair runs round a circle of 17 cm across and
  // the estimate loses it; the turns in which foot A's array stalled were all of that kind
  // (docs/mission.md, "The skid turn's slow mode"). Which rate a turn takes differs with the way
  // round. So once the commanded rate is up for turn_rate_settle_s, the gyro's rate is measured
  // over turn_rate_window_s: a turn slower than turn_min_rate stops and goes the other way round
  // to the same heading (a full turn: a full turn the other way, back to where it began), once,
  // where that sweep fits on the face.
  // The turn that ends where a turn by dphi would, the other way round from `done` of it; a full
  // turn (the survey's) stays a full turn, back over what was turned.
  static double other_way_round(double dphi, double done) {
    const double full = std::copysign(2 * std::numbers::pi, dphi);
    const double back = (dphi - done) - full;
    return std::abs(dphi) >= 2 * std::numbers::pi - 1e-9 ? back - full : back;
  }
  bool turn(int member, double dphi, const std::string& why, bool may_reverse = true) {
    if (!turn_fits(member, dphi)) {
      event(fmt::format("{}: no room to turn on '{}' (a foot would leave the face)", why, ex.drawing_.members[member].name));
      return true;
    }
    enter(Mode::mobile, fmt::format("{}: turning {:.0f} deg in place on '{}'", why, dphi * 180 / std::numbers::pi, ex.drawing_.members[member].name));
    const control::Pose2 q0 = odometry.pose();
    const double dt = 1.0 / p.control_rate_hz, t0 = now();
    const double per_wheel = 1.0 / p.drive.wheel_radius;
    double done = 0.0, last_frame = 0.0, phi = q0.phi;  // turned so far (unwrapped), rad
    double moved_for = 0.0;                              // the turn for which the geometry's displacement is in
    double omega = 0.0;                                  // commanded turn rate, ramped
    double up_since = -1.0, window_from = 0.0;           // the commanded rate at turn_rate since; `done` as the window began
    bool reached = false, measured = !may_reverse || p.turn_min_rate <= 0.0, windowing = false, reverse = false;
    const double timeout = p.turn_timeout_s * std::max(1.0, std::abs(dphi) / std::numbers::pi);
    while (alive && !faulted && now() - t0 < timeout) {
      if (!wait(dt)) break;
      turn_step(dt);
      if (!magnets_healthy()) break;
      done += control::wrap_angle(odometry.pose().phi - phi);
      phi = odometry.pose().phi;
      follow_turn(q0, done, moved_for, dphi >= 0 ? 1.0 : -1.0);
      const double err = dphi - done;
      if (std::abs(err) < p.turn_tolerance_rad) {
        reached = true;
        break;
      }
      double vl = 0, vr = 0;
      const double want = std::clamp(p.turn_gain * err, -p.turn_rate, p.turn_rate);
      omega = std::clamp(want, omega - p.turn_accel * dt, omega + p.turn_accel * dt);
      if (!measured) {
        const double t = now() - t0;
        if (std::abs(omega) < p.turn_rate - 1e-9) {
          up_since = -1.0;
          windowing = false;
        } else if (up_since < 0) {
          up_since = t;
        } else if (!windowing && t - up_since >= p.turn_rate_settle_s) {
          windowing = true;
          window_from = done;
        } else if (windowing && t - up_since >= p.turn_rate_settle_s + p.turn_rate_window_s) {
          measured = true;
          const double rate = std::abs(done - window_from) / p.turn_rate_window_s;
          const double other = other_way_round(dphi, done);
          if (rate < p.turn_min_rate) {
            reverse = turn_fits(member, other);
            event(fmt::format("{}: turning {:.1f} deg/s after {:.0f} deg, slower than {:.1f} deg/s (the skid's walking mode): {}", why,
                              rate * 180 / std::numbers::pi, std::abs(done) * 180 / std::numbers::pi, p.turn_min_rate * 180 / std::numbers::pi,
                              reverse ? fmt::format("the other way round, {:.0f} deg", other * 180 / std::numbers::pi)
                                      : "the other way round does not fit, on as it is"));
            if (reverse) break;
          }
        }
      }
      control::mix(0.0, omega, p.drive, vl, vr);
      body.drive->command(Foot::a, vl * per_wheel, vr * per_wheel);
      body.drive->command(Foot::b, -vr * per_wheel, -vl * per_wheel);
      if (std::abs(done - last_frame) >= p.turn_frame_rad) {
        last_frame = done;
        look();
      }
    }
    body.drive->command(Foot::a, 0, 0);
    body.drive->command(Foot::b, 0, 0);
    if (!alive || faulted) return false;
    Rest rest;
    for (double t = 0; t < 0.5 && wait(dt); t += dt) {  // settle, integrating the gyro as it does
      if (p.still_updates) rest_step(dt, rest);
      else turn_step(dt);
      done += control::wrap_angle(odometry.pose().phi - phi);
      phi = odometry.pose().phi;
      follow_turn(q0, done, moved_for, dphi >= 0 ? 1.0 : -1.0);
    }
    if (reverse) return turn(member, other_way_round(dphi, done), why, false);
    event(fmt::format("{}: turned {:.1f} deg{}", why, done * 180 / std::numbers::pi, reached ? "" : " (timed out)"));
    look();
    return true;
  }

  // A full turn in place, frames all the way: the camera, looking down ahead, sees the face around
  // and behind (all but a disc about the robot, which the lane's frames saw). One way round:
  // reversing the skid jolts the feet.
  bool survey(int member) {
    if (!p.survey) return true;
    if (p.views.enabled) {
      int samples = 0;
      const double seen = 1.0 - static_cast<double>(unseen_on(member, samples).size()) / std::max(1, samples);
      if (samples > 0 && seen >= p.views.target_seen) {
        event(fmt::format("no survey: the map has seen {:.0f} % of '{}'", 100.0 * seen, ex.drawing_.members[member].name));
        return true;
      }
    }
    return turn(member, 2 * std::numbers::pi, "survey");
  }

  // ---- mobile: views, what the lane did not see ----
  // The member's drawn face sampled every views.sample_m: the samples its map has not seen (world
  // points), and how many samples the face has.
  std::vector<Eigen::Vector3d> unseen_on(int member, int& samples) const {
    const DrawnMember& dm = ex.drawing_.members[member];
    const MemberInspection& mi = ex.report_.members[member];
    std::vector<Eigen::Vector3d> unseen;
    samples = 0;
    const Eigen::AlignedBox2d box = dm.face.bounds();
    const std::vector<std::int8_t> cells = mi.map ? mi.map->cells() : std::vector<std::int8_t>{};
    for (double y = box.min().y() + 0.5 * p.views.sample_m; y < box.max().y(); y += p.views.sample_m)
      for (double x = box.min().x() + 0.5 * p.views.sample_m; x < box.max().x(); x += p.views.sample_m) {
        const Eigen::Vector2d xy(x, y);
        if (!dm.face.contains(xy)) continue;
        ++samples;
        if (mi.map) {
          const inspection::SurfaceGrid& g = mi.map->grid();
          const int c = static_cast<int>(std::floor((x - g.origin.x()) / g.cell)), r = static_cast<int>(std::floor((y - g.origin.y()) / g.cell));
          if (c >= 0 && r >= 0 && c < g.cols && r < g.rows && cells[static_cast<std::size_t>(r) * g.cols + c] >= 0) continue;
        }
        unseen.push_back(dm.T_world_member * Eigen::Vector3d(x, y, 0.0));
      }
    return unseen;
  }
  // The way back from q to `home`: turn the midpoint towards home's (`first`), drive `distance`
  // there, turn to home's heading (`last`, from `bearing`); nothing to drive when the midpoints are
  // within views.return_within_m (then only `last`, from q's heading). The turns' skid moves the
  // midpoint by centimetres: with a 2 cm threshold two_slabs seed 8 turned 116 deg to face a point
  // 2 cm behind it, found no room to drive or to turn back, and ended stuck facing away from the wall.
  struct WayBack {
    double first = 0.0, distance = 0.0, bearing = 0.0, last = 0.0;
  };
  WayBack way_back(const control::Pose2& q, const control::Pose2& home) const {
    const Eigen::Vector2d d = midpoint(home) - midpoint(q);
    if (d.norm() < p.views.return_within_m) return {0.0, 0.0, q.phi, control::wrap_angle(home.phi - q.phi)};
    const double b = std::atan2(d.y(), d.x());
    return {control::wrap_angle(b - q.phi), d.norm(), b, control::wrap_angle(home.phi - b)};
  }
  // Whether the way back all stays on the face.
  bool way_back_fits(int member, const control::Pose2& q, const control::Pose2& home) const {
    const WayBack w = way_back(q, home);
    if (w.distance == 0.0) return turn_fits(member, q, w.last);
    if (!turn_fits(member, q, w.first) || lane_length(member, world_of(turned(q, w.first))) < w.distance - 0.01) return false;
    return turn_fits(member, foot_a_at(midpoint(home), w.bearing), w.last);
  }
  // How far (rad) the way back turns.
  double way_back_turn(const control::Pose2& q, const control::Pose2& home) const {
    const WayBack w = way_back(q, home);
    return std::abs(w.first) + std::abs(w.last);
  }
  bool go_back(int member, const control::Pose2& home) {
    const WayBack w = way_back(odometry.pose(), home);
    if (w.distance > 0.0) {
      if (!turn(member, w.first, "back to the views' start")) return false;
      const control::Pose2 t = odometry.pose();
      const Eigen::Vector2d e = midpoint(home) - midpoint(t);
      const double along = e.dot(Eigen::Vector2d(std::cos(t.phi), std::sin(t.phi)));
      if (along > 0.01 && !drive_straight(member, along, false, "back to the views' start")) return false;
    }
    // Home's heading the short way round, or the long way where only that fits.
    double a = control::wrap_angle(home.phi - odometry.pose().phi);
    if (std::abs(a) < p.turn_tolerance_rad) return true;
    if (!turn_fits(member, a) && turn_fits(member, a - std::copysign(2 * std::numbers::pi, a))) a -= std::copysign(2 * std::numbers::pi, a);
    return turn(member, a, "back to the views' start");
  }
  // A marker of the drawing fully in the camera's view (its four corners predicted seen) with foot A at q.
  bool marker_in_view(const ViewModel& m, const control::Pose2& q) const {
    ViewParams whole = p.views;
    whole.image_margin = 0.01;  // the detector needs the marker whole in the image, no more
    for (const localization::MapMarker& mk : ex.drawing_.markers.markers) {
      bool all = true;
      for (double a : {-0.5, 0.5})
        for (double b : {-0.5, 0.5}) all = all && sees(m, whole, q, mk.T_world_marker * Eigen::Vector3d(a * mk.size, b * mk.size, 0.0));
      if (all) return true;
    }
    return false;
  }
  // Before the lane, on a level face: moves (mission/views.hpp) that show the camera what the lane
  // will not (under and behind the start, the sides), until the map and the lane to come have seen
  // views.target_seen of the face, no move shows enough, or the budget is spent; then back to where
  // they began, a "home" a little along the lane where the robot can turn round and a marker of the
  // drawing is in view. The turns' skid moves the feet's midpoint by a few centimetres that nothing
  // measures; the marker's fix at home takes that error out before the lane and the jump. Without
  // such a home there are no views. The prediction uses the last frame's mount; what the frames
  // then show is what the map keeps.
  bool look_around(int member) {
    if (!p.views.enabled || p.views.max_moves == 0) return true;
    ViewModel m;
    m.camera = p.camera;
    m.T_base_camera = T_base_camera;
    m.range_m = p.inspect_range_m;
    m.turn_frame_rad = p.turn_frame_rad;
    m.frame_every_m = p.frame_every_m;
    m.speed = p.tracking.speed;
    m.world = [this](const control::Pose2& q) { return world_of(q); };
    m.turned = [this](const control::Pose2& q, double a) { return turned(q, a); };
    m.turn_fits = [this, member](const control::Pose2& q, double a) { return turn_fits(member, q, a); };
    m.room_ahead = [this, member](const control::Pose2& q) { return lane_length(member, world_of(q)); };
    const std::string name = ex.drawing_.members[member].name;
    // Home: the nearest pose along the lane from which a half turn fits and a marker is in view.
    const control::Pose2 q0 = odometry.pose();
    const double room = lane_length(member);
    std::optional<double> ahead;
    for (double d = 0.0; d <= std::min(room, p.views.home_within_m) + 1e-9 && !ahead; d += 0.01) {
      const control::Pose2 q{q0.x + d * std::cos(q0.phi), q0.y + d * std::sin(q0.phi), q0.phi};
      if (turn_fits(member, q, std::numbers::pi) && turn_fits(member, q, -std::numbers::pi) && marker_in_view(m, q)) ahead = d;
    }
    if (!ahead) {
      event(fmt::format("views: no place within {:.2f} m along the lane on '{}' where the robot can turn round with a marker in view; none",
                        p.views.home_within_m, name));
      return true;
    }
    if (*ahead > 0.01 && !drive_straight(member, *ahead, false, "to the views' start")) return false;
    const control::Pose2 home = odometry.pose();
    m.can_return = [this, member, &home](const control::Pose2& q) { return way_back_fits(member, q, home); };
    m.return_turn = [this, &home](const control::Pose2& q) { return way_back_turn(q, home); };
    double turned_so_far = 0.0;
    // What the lane from home will see (the same prediction) is no target for the views.
    std::vector<control::Pose2> lane;
    for (double s = 0.0; s <= lane_length(member) + 1e-9; s += p.frame_every_m)
      lane.push_back({home.x + s * std::cos(home.phi), home.y + s * std::sin(home.phi), home.phi});
    const auto the_lane_sees = [&](const Eigen::Vector3d& x) {
      for (const control::Pose2& f : lane)
        if (sees(m, p.views, f, x)) return true;
      return false;
    };
    const double t0 = now();
    int moves = 0;
    for (; moves < p.views.max_moves; ++moves) {
      int samples = 0;
      std::vector<Eigen::Vector3d> unseen = unseen_on(member, samples);
      std::erase_if(unseen, the_lane_sees);
      const double seen = samples ? 1.0 - static_cast<double>(unseen.size()) / samples : 1.0;
      if (seen >= p.views.target_seen) {
        event(fmt::format("views: the map and the lane to come see {:.0f} % of '{}'", 100 * seen, name));
        break;
      }
      m.turn_left = p.views.max_turn_deg * std::numbers::pi / 180 - turned_so_far;
      const std::optional<ViewMove> v = next_view(unseen, samples, odometry.pose(), m, p.views);
      if (!v) {
        event(fmt::format("views: with the lane to come {:.0f} % of '{}' seen; no move that fits (and the turns left) shows {:.0f} % more", 100 * seen,
                          name, 100 * p.views.min_gain));
        break;
      }
      if (now() - t0 + v->seconds > p.views.budget_s) {
        event(fmt::format("views: with the lane to come {:.0f} % of '{}' seen; the budget of {:.0f} s is spent", 100 * seen, name, p.views.budget_s));
        break;
      }
      enter(Mode::mobile, fmt::format("views: with the lane to come {:.0f} % of '{}' seen; turn {:.0f} deg, drive {:.2f} m, turn {:.0f} deg to see "
                                      "{:.0f} % more",
                                      100 * seen, name, v->turn * 180 / std::numbers::pi, v->drive, v->turn_after * 180 / std::numbers::pi,
                                      100.0 * v->gain / samples));
      if (v->turn != 0.0 && !turn(member, v->turn, "view")) return false;
      if (v->drive > 0.0 && !drive_straight(member, v->drive, false, "view", true)) return false;
      if (v->turn_after != 0.0 && !turn(member, v->turn_after, "view")) return false;
      turned_so_far += std::abs(v->turn) + std::abs(v->turn_after);
    }
    if (moves == 0) return true;
    if (!go_back(member, home)) return false;
    const int fixes = report().marker_fixes;
    look();
    event(report().marker_fixes > fixes ? "views: back at their start, a marker fix" : "views: back at their start, but no marker fix");
    return true;
  }

  void run(std::optional<std::string> goal) {
    const auto n = ex.drawing_.members.size();
    report().members.assign(n, {});
    for (std::size_t i = 0; i < n; ++i) report().members[i].member = static_cast<int>(i);
    enter(Mode::start, "arrays untouched, settling");
    body.magnets->command(Foot::a, MagnetMode::untouched);
    body.magnets->command(Foot::b, MagnetMode::untouched);
    // Settling at rest: the odometry learns the gyro's bias.
    {
      const hal::WheelTicks k = body.drive->ticks(Foot::a);
      odometry.set_ticks(static_cast<long>(k.left), static_cast<long>(k.right));
    }
    if (!settle(p.settle_s)) return end(MissionStatus::aborted);
    if (!magnets_healthy()) return end(MissionStatus::aborted);
    {
      const auto [sxy, sphi] = pose_sigmas();
      rebase(estimate(), sxy, sphi);
    }
    enter(Mode::localise, "first frame: markers, switching decision, inspection");
    look();
    int current = member_at(ex.drawing_, estimate().translation(), p.member_tolerance_m);
    standing = current;
    if (current < 0) {
      report().reason = "the start is not on any drawn member";
      return end(MissionStatus::aborted);
    }
    std::optional<int> goal_index;
    if (goal) {
      goal_index = ex.drawing_.find(*goal);
      if (*goal_index < 0) {
        report().reason = fmt::format("the goal '{}' is not a member of the drawing", *goal);
        return end(MissionStatus::aborted);
      }
    }
    report().route = plan_route(ex.drawing_, current, goal_index);
    std::string route_text;
    for (int i : report().route) route_text += (route_text.empty() ? "" : " -> ") + ex.drawing_.members[i].name;
    event("route: " + route_text);
    if (goal_index && report().route.empty()) {
      report().reason = fmt::format("the goal '{}' cannot be reached over the drawing's links", *goal);
      return end(MissionStatus::stuck);
    }
    std::size_t next = 1;
    for (int jumps = 0; alive && !faulted; ++jumps) {
      report().members[current].visited = true;
      // What the lane will not see, where the face is level (a turn on a wall would fight gravity).
      if (std::abs(T_world_surface.linear().col(2).z()) > 0.9 && !look_around(current)) break;
      if (!drive_straight(current, 1e9, true, "lane")) break;
      enter(Mode::perceive, "at the lane's end: a fresh frame");
      look();
      while (next < report().route.size() && report().members[report().route[next]].visited) ++next;
      if (next >= report().route.size()) {
        // The last member: a survey where it is level (a turn on a wall would fight gravity).
        if (std::abs(T_world_surface.linear().col(2).z()) > 0.9 && !survey(current)) break;
        enter(Mode::done, "every member of the route visited");
        return end(MissionStatus::completed);
      }
      if (jumps >= p.max_jumps) {
        report().reason = fmt::format("the jump limit ({}) is reached", p.max_jumps);
        return end(MissionStatus::stuck);
      }
      // The next member: the first unvisited one of the route on which this frame offers landings
      // (the route is the drawing's order; what the camera sees decides which of them is next).
      int target = report().route[next];
      std::vector<planning::LandingCandidate> found;
      std::string unseen;
      for (std::size_t k = next; k < report().route.size() && found.empty(); ++k) {
        const int m = report().route[k];
        if (report().members[m].visited) continue;
        found = landing_candidates(m);
        if (found.empty()) unseen += fmt::format("{}'{}': {}", unseen.empty() ? "" : "; ", ex.drawing_.members[m].name, candidate_note);
        else target = m;
      }
      if (found.empty()) {
        enter(Mode::inchworm, "no landing in view on any unvisited member of the route");
        report().reason = "no landing in view on any unvisited member of the route (" + unseen + ")";
        return end(MissionStatus::stuck);
      }
      // The landings seen from here, kept in the world; then closer, to a stance from which they are
      // within reach (the camera, looking down ahead, cannot see a landing that close).
      {
        const double d = choose_stance(current, found);
        if (d > 0.01 && !drive_straight(current, d, false, "approach")) break;
      }
      if (!survey(current)) break;
      enter(Mode::perceive, fmt::format("within reach of '{}': a fresh frame of its plane", ex.drawing_.members[target].name));
      look();
      // Landings that old (a survey turn's heading drift since) would put the foot where the steel
      // is not: no jump on them.
      if (!onto_fresh_plane(target, found)) {
        report().reason = fmt::format("'{}' is not in view within reach: no jump on landings seen before", ex.drawing_.members[target].name);
        return end(MissionStatus::stuck);
      }
      int reachable = 0;
      found = reachable_first(found, reachable);
      event(fmt::format("{} of the {} landings handed to the landing choice are within reach from here", reachable, found.size()));
      if (!jump(current, target, found)) {
        if (faulted || !alive) break;
        report().reason = report().jumps.back().reason;
        return end(MissionStatus::stuck);
      }
      current = standing = target;
      enter(Mode::localise, fmt::format("on '{}': first frame", ex.drawing_.members[current].name));
      look();
    }
    return end(MissionStatus::aborted);
  }

  void end(MissionStatus s) {
    report().status = s;
    if (!faulted) {
      body.drive->command(Foot::a, 0, 0);
      body.drive->command(Foot::b, 0, 0);
    }
    if (ex.mode_ != Mode::hold) ex.mode_ = Mode::done;
    event(fmt::format("mission {}{}", to_string(s), report().reason.empty() ? "" : ": " + report().reason));
  }
};

Executive::Executive(hal::Robot body, const kinematics::RobotModel& robot, Drawing drawing, MissionParams params,
                     const inspection::Segmenter* segmenter, const Eigen::Isometry3d& start)
    : drawing_(std::move(drawing)) {
  params.validate();
  if (drawing_.links.size() != drawing_.members.size()) throw core::InputError("mission: the drawing is not connected (call connect())");
  impl_ = std::make_unique<Impl>(*this, body, robot, std::move(params), segmenter, start);
}

Executive::~Executive() = default;

const MissionReport& Executive::run(std::optional<std::string> goal) {
  report_ = {};
  impl_->run(std::move(goal));
  return report_;
}

Eigen::Isometry3d Executive::estimate() const { return impl_->estimate(); }

}  // namespace ara::mission
