#include "ara/sim/mjcf.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::sim {

void PhysicsParams::validate() const {
  core::require_positive("physics.timestep_s", timestep_s);
  if (timestep_s > 0.005) throw core::ParameterError(fmt::format("physics.timestep_s ({}) must be at most 0.005 s", timestep_s));
  const double ms = timestep_s * 1000.0;
  if (std::abs(ms - std::round(ms)) > 1e-9)
    throw core::ParameterError(fmt::format("physics.timestep_s ({}) must be a whole number of the 1 ms control periods", timestep_s));
  core::require_positive("physics.solver_iterations", solver_iterations);
  core::require_non_negative("physics.noslip_iterations", noslip_iterations);
  core::require_positive("physics.impratio", impratio);
  if (contact_timeconst_s < 2 * timestep_s)
    throw core::ParameterError(fmt::format("physics.contact_timeconst_s ({}) must be at least two timesteps ({})", contact_timeconst_s,
                                           2 * timestep_s));
  core::require_positive("physics.joint_armature", joint_armature);
  core::require_positive("physics.joint_kp", joint_kp);
  core::require_non_negative("physics.joint_kd", joint_kd);
  core::require_positive("physics.wheel_armature", wheel_armature);
  core::require_positive("physics.wheel_kp", wheel_kp);
  core::require_non_negative("physics.wheel_kd", wheel_kd);
  core::require_positive("physics.wheel_mass_kg", wheel_mass_kg);
  core::require_positive("physics.pad_radius_m", pad_radius_m);
  core::require_positive("physics.body_clearance_m", body_clearance_m);
}

namespace {

std::string vec(const Eigen::Vector3d& v) { return fmt::format("{:.9g} {:.9g} {:.9g}", v.x(), v.y(), v.z()); }

std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return fmt::format("{:.12g} {:.12g} {:.12g} {:.12g}", q.w(), q.x(), q.y(), q.z());
}

std::string frame(const Eigen::Isometry3d& T) { return fmt::format("pos=\"{}\" quat=\"{}\"", vec(T.translation()), quat(T.linear())); }

std::vector<double> merged_coordinates(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > 1e-5) out.push_back(x);
  return out;
}

// The geoms of one foot in its sole frame (z out of the sole, x forward): body box, two wheels on
// hinges, the array's four face pads, and on foot A the IMU site and the camera's mass.
std::string foot_xml(int foot, const core::RobotFacts& f, const PhysicsParams& p) {
  const char* name = names::kFoot[foot];
  const double pads_mass = 4 * 0.001;
  const double body_mass = f.masses.foot_kg - 2 * p.wheel_mass_kg - pads_mass;
  std::string s;
  s += fmt::format(R"(<geom name="{0}_body" type="box" group="1" size="{1}" pos="0 0 {2:.9g}" mass="{3:.9g}"/>)", name,
                   vec(f.foot_body / 2), p.body_clearance_m + f.foot_body.z() / 2, body_mass);
  s += "\n";
  const double r = p.pad_radius_m;
  int k = 0;
  for (double sx : {1.0, -1.0})
    for (double sy : {1.0, -1.0})
      s += fmt::format(R"(<geom name="{0}_pad{1}" type="sphere" group="2" size="{2:.9g}" pos="{3:.9g} {4:.9g} {2:.9g}" mass="0.001" friction="{5:.9g} 0.005 0.0001"/>)"
                       "\n",
                       name, k++, r, sx * (f.magnets.length / 2 - r), sy * (f.magnets.width / 2 - r), f.magnets.friction);
  for (int side = 0; side < 2; ++side) {
    const double y = (side == 0 ? 1.0 : -1.0) * f.wheels.track / 2;
    const double inertia = 0.5 * p.wheel_mass_kg * f.wheels.radius * f.wheels.radius;
    s += fmt::format(R"(<body name="{0}" pos="0 {1:.9g} {2:.9g}"><joint name="{0}" type="hinge" axis="0 1 0" armature="{3:.9g}" damping="{7:.9g}"/>)"
                     R"(<geom name="{0}" type="sphere" group="2" size="{2:.9g}" mass="{4:.9g}" friction="{5:.9g} 0.005 0.0001"/>)"
                     R"(<inertial pos="0 0 0" mass="{4:.9g}" diaginertia="{6:.9g} {6:.9g} {6:.9g}"/></body>)"
                     "\n",
                     names::kWheel[foot][side], y, f.wheels.radius, p.wheel_armature, p.wheel_mass_kg, f.wheels.friction, inertia,
                     p.wheel_kd);
  }
  if (foot == 0) {
    s += R"(<site name="imu" pos="0 0 0.056"/>)" "\n";
    s += fmt::format(R"(<geom name="camera" type="box" group="3" contype="0" conaffinity="0" size="0.02 0.05 0.02" {} mass="{:.9g}"/>)"
                     "\n",
                     frame(f.T_base_camera), std::max(f.masses.camera_kg, 1e-4));
  }
  return s;
}

}  // namespace

std::vector<SteelBox> steel_boxes(const world::Member& m) {
  std::vector<double> xs, ys;
  auto take = [&](const core::Polygon2& poly) {
    for (const auto& v : poly) {
      xs.push_back(v.x());
      ys.push_back(v.y());
    }
  };
  take(m.face.outline);
  for (const auto& h : m.face.holes) take(h);
  xs = merged_coordinates(xs);
  ys = merged_coordinates(ys);
  // Runs of kept cells per row, then runs of equal spans stacked across rows.
  struct Span {
    double x0, x1, y0, y1;
  };
  std::vector<Span> open, done;
  for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
    std::vector<Span> row;
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      const Eigen::Vector2d c(0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1]));
      if (!m.face.contains(c)) continue;
      if (!row.empty() && row.back().x1 == xs[i])
        row.back().x1 = xs[i + 1];
      else
        row.push_back({xs[i], xs[i + 1], ys[j], ys[j + 1]});
    }
    std::vector<Span> next;
    for (Span s : row) {
      auto it = std::find_if(open.begin(), open.end(), [&](const Span& o) { return o.x0 == s.x0 && o.x1 == s.x1 && o.y1 == s.y0; });
      if (it != open.end()) {
        s.y0 = it->y0;
        open.erase(it);
      }
      next.push_back(s);
    }
    done.insert(done.end(), open.begin(), open.end());
    open = std::move(next);
  }
  done.insert(done.end(), open.begin(), open.end());
  std::vector<SteelBox> out;
  for (const Span& s : done) {
    SteelBox b;
    b.member = m.name;
    b.half_size = Eigen::Vector3d(0.5 * (s.x1 - s.x0), 0.5 * (s.y1 - s.y0), 0.5 * m.thickness);
    b.pose = m.pose * Eigen::Translation3d(0.5 * (s.x0 + s.x1), 0.5 * (s.y0 + s.y1), -0.5 * m.thickness);
    out.push_back(b);
  }
  return out;
}

std::string robot_world_mjcf(const kinematics::RobotModel& robot, const core::RobotFacts& facts, const world::World& world,
                             const InitialPose& start, const PhysicsParams& p) {
  p.validate();
  facts.validate();
  if (!start.T_world_foot_a.matrix().allFinite() || !start.q.allFinite())
    throw core::InputError("sim: the initial pose or joint angles are not finite");
  std::string x;
  x += "<mujoco model=\"ara_on_steel\">\n<compiler angle=\"radian\" autolimits=\"true\"/>\n";
  x += fmt::format(R"(<option timestep="{:.9g}" gravity="0 0 -9.81" cone="elliptic" impratio="{:.9g}" iterations="{}" tolerance="1e-10" noslip_iterations="{}"><flag energy="enable"/></option>)"
                   "\n",
                   p.timestep_s, p.impratio, p.solver_iterations, p.noslip_iterations);
  x += "<size njmax=\"1000\" nconmax=\"300\"/>\n";
  // Robot geoms collide with the steel only (contype 0, conaffinity 1 against steel's 1, 0); the
  // steel's friction is the minimum so that each robot geom's own coefficient applies (MuJoCo takes the larger).
  x += fmt::format(R"(<default><geom contype="0" conaffinity="1" condim="3" solref="{:.9g} 1" solimp="0.95 0.99 0.0005"/><joint damping="0"/></default>)"
                   "\n",
                   p.contact_timeconst_s);
  x += "<worldbody>\n";
  int index = 0;
  for (const world::Member& m : world.members)
    for (const SteelBox& b : steel_boxes(m))
      x += fmt::format(R"(<geom name="steel{}:{}" type="box" group="0" contype="1" conaffinity="0" friction="0 0 0" size="{}" {}/>)" "\n",
                       index++, m.name, vec(b.half_size), frame(b.pose));
  const Eigen::Isometry3d root = start.T_world_foot_a * Eigen::Translation3d(0, 0, start.lift_m);
  x += fmt::format("<body name=\"foot_a\" {}>\n<freejoint name=\"root\"/>\n", frame(root));
  x += foot_xml(0, facts, p);
  // The arm: each link's body at its joint's origin, the URDF's boxes placed in the joint frame.
  const auto& joints = robot.a_to_b.joints();
  std::vector<Eigen::Isometry3d> joint_frames;  // base frame, q = 0
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (const auto& j : joints) joint_frames.push_back(T = T * j.origin);
  const std::vector<Eigen::Isometry3d> link_poses = robot.link_poses(kinematics::JointVector::Zero());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const auto& j = joints[i];
    x += fmt::format("<body name=\"link{}\" {}>\n", i + 1, frame(j.origin));
    x += fmt::format(R"(<joint name="{}" type="hinge" axis="{}" range="{:.12g} {:.12g}" armature="{:.9g}" damping="{:.9g}"/>)" "\n",
                     names::kJoint[i], vec(j.axis), j.lower, j.upper, p.joint_armature, p.joint_kd);
    bool any = false;
    for (std::size_t l = 0; l < robot.chain_links.size(); ++l) {
      const std::string& link = robot.chain_links[l];
      if (link == "base_link" || link == "end_effector" || link == robot.a_to_b.tip()) continue;
      // The link that follows joint i: its pose in the joint frame at q = 0.
      const Eigen::Isometry3d in_joint = joint_frames[i].inverse() * link_poses[l];
      if (in_joint.translation().norm() > 1e-9 || !in_joint.linear().isIdentity(1e-9)) continue;
      for (const auto& b : robot.boxes)
        if (b.link == link) {
          x += fmt::format(R"(<geom name="{}_box" type="box" group="1" size="{}" {} mass="{:.9g}"/>)" "\n", link, vec(b.size / 2),
                           frame(b.origin), facts.masses.link_kg);
          any = true;
        }
    }
    if (!any)
      x += fmt::format(R"(<inertial pos="0 0 0.04" mass="{:.9g}" diaginertia="2e-4 2e-4 1e-4"/>)" "\n", facts.masses.link_kg);
  }
  x += fmt::format("<body name=\"foot_b\" {}>\n", frame(robot.a_to_b.tip_origin()));
  x += foot_xml(1, facts, p);
  x += "</body>\n";
  for (std::size_t i = 0; i < joints.size(); ++i) x += "</body>\n";
  x += "</body>\n</worldbody>\n<actuator>\n";
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const double effort = joints[i].effort > 0 ? joints[i].effort : 1e3;
    x += fmt::format(R"(<motor name="{0}" joint="{0}" ctrlrange="{1:.9g} {2:.9g}"/>)" "\n", names::kJoint[i], -effort, effort);
  }
  for (int foot = 0; foot < 2; ++foot)
    for (int side = 0; side < 2; ++side)
      x += fmt::format(R"(<motor name="{0}" joint="{0}" ctrlrange="{1:.9g} {2:.9g}"/>)" "\n", names::kWheel[foot][side],
                       -facts.wheels.stall_torque, facts.wheels.stall_torque);
  x += "</actuator>\n<sensor>\n<gyro name=\"gyro\" site=\"imu\"/>\n<accelerometer name=\"accel\" site=\"imu\"/>\n"
       "<framequat name=\"attitude\" objtype=\"site\" objname=\"imu\"/>\n</sensor>\n</mujoco>\n";
  // Joint angles: the arm starts at start.q (set on mjData by the simulation).
  return x;
}

}  // namespace ara::sim
