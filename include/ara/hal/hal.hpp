#pragma once
// The robot's body as small interfaces (DESIGN.md: hal). Controllers and the mission talk only to
// these; behind them is the MuJoCo simulation (ara::sim), the firmware over a serial link, or the
// real robot. No backend is included here. SI units; every reading carries the clock's time.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "ara/control/magnet.hpp"
#include "ara/core/cloud.hpp"
#include "ara/core/image.hpp"
#include "ara/kinematics/chain.hpp"

namespace ara::hal {

enum class Foot : int { a = 0, b = 1 };
const char* to_string(Foot foot);
inline Foot other(Foot f) { return f == Foot::a ? Foot::b : Foot::a; }

/// Time as the robot sees it (s, monotonic, from an arbitrary origin).
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now_s() const = 0;
  /// Returns at `t_s` (the real robot sleeps; the simulation steps its physics until then); false
  /// when the body can no longer run (the simulation stopped: fallen, or its run was ended).
  virtual bool wait_until(double t_s) = 0;
};

/// Cumulative encoder counts of one foot's two wheels (positive: the foot's +x).
struct WheelTicks {
  std::int64_t left = 0, right = 0;
  double stamp_s = 0.0;
};

/// The wheels: a velocity command per wheel (rad/s, positive rolls the foot along its +x), held
/// until the next one; encoders in counts (ticks_per_revolution per turn).
class Drive {
 public:
  virtual ~Drive() = default;
  virtual void command(Foot foot, double left_rad_s, double right_rad_s) = 0;
  virtual WheelTicks ticks(Foot foot) const = 0;
  virtual int ticks_per_revolution() const = 0;
};

/// One IMU sample, in the IMU's frame (foot A's base frame): rate (rad/s, the mean since the previous
/// read, as a delta-angle output gives it), specific force (m/s^2,
/// gravity included, as an accelerometer reads it) and the attitude estimate the IMU reports.
struct ImuSample {
  Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world (gravity up) to IMU
  double stamp_s = 0.0;
};

class Imu {
 public:
  virtual ~Imu() = default;
  virtual ImuSample read() = 0;
};

/// One array's state as its controller (the microcontroller's) reports it.
struct MagnetReading {
  control::MagnetMeasurement gaps;       // the two distance sensors (m, NaN out of range)
  control::MagnetMode target = control::MagnetMode::untouched;
  control::MagnetStatus status = control::MagnetStatus::moving;
  control::MagnetFault fault = control::MagnetFault::none;
  double stamp_s = 0.0;
};

/// The magnet arrays: a mode per foot (touched 0 mm, untouched 1 mm, released: lifted off); the
/// distance control runs below this interface, as on the microcontroller.
class MagnetArray {
 public:
  virtual ~MagnetArray() = default;
  virtual void command(Foot foot, control::MagnetMode mode) = 0;
  virtual MagnetReading read(Foot foot) const = 0;
};

/// A joint trajectory: times (s, from its start, increasing) and joint angles (rad, robot order).
struct JointTrajectory {
  std::vector<double> t;
  std::vector<kinematics::JointVector> q;
};

/// The 6-DoF arm: position targets reached within the joints' velocity limit, or a trajectory
/// followed from now; measured angles from the joint encoders.
class Arm {
 public:
  virtual ~Arm() = default;
  virtual void set_target(const kinematics::JointVector& q) = 0;
  virtual void follow(const JointTrajectory& trajectory) = 0;
  /// True while a trajectory or a target is still being approached.
  virtual bool moving() const = 0;
  virtual kinematics::JointVector joint_angles() const = 0;
  /// The torque limit of one joint's servo (0-5; N m, clamped to its rated effort; infinity: the
  /// effort). A limited servo still holds its target against smaller loads and yields to larger
  /// ones: a touching-down foot's wrist is made compliant so that its magnets seat the sole flat.
  /// Throws InputError on a bad joint or a negative or NaN limit.
  virtual void set_torque_limit(int joint, double limit_nm) = 0;
};

/// One RGB-D frame: organised cloud in the optical frame, its colour, when it was taken, and the
/// camera's mount on the robot (T_base_camera, base = foot A's sole).
struct DepthFrame {
  core::Cloud cloud;
  core::RgbImage rgb;
  double stamp_s = 0.0;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
};

class DepthCamera {
 public:
  virtual ~DepthCamera() = default;
  /// Takes a frame now (blocking until it is there).
  virtual DepthFrame capture() = 0;
};

/// The whole body, as the mission sees it.
struct Robot {
  Clock* clock = nullptr;
  Drive* drive = nullptr;
  Imu* imu = nullptr;
  MagnetArray* magnets = nullptr;
  Arm* arm = nullptr;
  DepthCamera* camera = nullptr;
};

}  // namespace ara::hal
