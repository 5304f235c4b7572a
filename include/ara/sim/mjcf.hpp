#pragma once
// The robot on its steel structure as MuJoCo XML (MJCF), generated in memory from the URDF's
// kinematics, config/robot.yaml's facts and a world file: nothing hand-written to drift from them.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/core/robot_facts.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "ara/world/world.hpp"
#include "ara/core/params.hpp"

namespace ara::sim {

/// Solver and actuator choices of the physics model (ours; docs/simulation.md gives the reasons).
struct PhysicsParams {
  double timestep_s = 0.004;
  int solver_iterations = 30;
  int noslip_iterations = 5;
  double impratio = 10.0;
  double contact_timeconst_s = 0.008;
  double joint_armature = 0.05;
  double joint_kp = 3000.0;
  double joint_kd = 30.0;
  double joint_ki = 15000.0;
  double wheel_armature = 0.002;
  double wheel_kp = 40.0;
  double wheel_kd = 0.5;
  double wheel_mass_kg = 0.1;
  double pad_radius_m = 0.004;
  double body_clearance_m = 0.003;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, timestep_s, "s", "one physics step and servo update (the magnet arrays run at 1 kHz inside it)");
    ARA_PARAM(v, solver_iterations, "", "MuJoCo's Newton solver");
    ARA_PARAM(v, noslip_iterations, "", "MuJoCo's no-slip post-solver: static friction without creep");
    ARA_PARAM(v, impratio, "", "frictional-to-normal impedance ratio (elliptic cones): stiff friction");
    ARA_PARAM(v, contact_timeconst_s, "s", "solref[0] of every contact (>= 2 timesteps)");
    ARA_PARAM(v, joint_armature, "kg m^2", "each arm joint's geared rotor reflected to the joint");
    ARA_PARAM(v, joint_kp, "N m/rad", "the arm servos' position gain");
    ARA_PARAM(v, joint_kd, "N m s/rad", "their damping (implicit, as joint damping; with velocity feedforward)");
    ARA_PARAM(v, joint_ki, "N m/(rad s)", "their integral (gravity), clamped to the effort");
    ARA_PARAM(v, wheel_armature, "kg m^2", "each wheel's geared rotor");
    ARA_PARAM(v, wheel_kp, "N m/rad", "the wheel servos (tracking the integrated velocity command)");
    ARA_PARAM(v, wheel_kd, "N m s/rad", "(implicit, with velocity feedforward)");
    ARA_PARAM(v, wheel_mass_kg, "kg", "each of the four wheels (part of the foot's mass)");
    ARA_PARAM(v, pad_radius_m, "m", "the array face's contact spheres at its corners");
    ARA_PARAM(v, body_clearance_m, "m", "the foot body's bottom above the sole (wheels and array face touch first)");
  }

  void validate() const;
};

/// A box of steel in the world frame (a member decomposed, holes left out).
struct SteelBox {
  std::string member;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // centre and axes in the world frame
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();     // m
};

/// A member as boxes covering its face minus its holes: rectangles on the grid of the outline's and
/// holes' vertex coordinates, merged along rows and then across rows (exact for rectilinear faces;
/// circular holes become their staircase at the polygon's vertices).
std::vector<SteelBox> steel_boxes(const world::Member& member);

/// Where the robot starts: foot A's sole in the world, the arm's joint angles.
struct InitialPose {
  Eigen::Isometry3d T_world_foot_a = Eigen::Isometry3d::Identity();
  kinematics::JointVector q = kinematics::JointVector::Zero();
  double lift_m = 0.0005;  // m, foot A starts this far above its pose (no initial penetration)
};

/// Names in the generated model (the simulation finds its bodies, joints and geoms by them).
namespace names {
inline constexpr const char* kFoot[2] = {"foot_a", "foot_b"};
inline constexpr const char* kWheel[2][2] = {{"wheel_a_left", "wheel_a_right"}, {"wheel_b_left", "wheel_b_right"}};
inline constexpr const char* kJoint[6] = {"j1", "j2", "j3", "j4", "j5", "j6"};
}  // namespace names

/// The MJCF text: world steel as static boxes (group 0), the robot with a free joint on foot A,
/// six hinge joints, two wheels per foot on hinges, the arrays' face pads (group 2, allowed to touch
/// steel with the wheels), the bodies (group 1, whose touching steel is a fall), an IMU site on foot
/// A with gyro, accelerometer and orientation sensors, and motors on every joint (torques are ours).
std::string robot_world_mjcf(const kinematics::RobotModel& robot, const core::RobotFacts& facts, const world::World& world,
                             const InitialPose& start, const PhysicsParams& params);

}  // namespace ara::sim
