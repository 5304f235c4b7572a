#pragma once
// The robot's facts that the paper leaves out (config/robot.yaml): one struct, read once, used by
// perception (the footprint), planning (the footprint, the camera), control (the wheels) and the
// simulation (everything, masses included). SI units.
#include <string>

#include <Eigen/Geometry>

namespace ara::core {

class YamlMap;

struct WheelFacts {
  double radius = 0.025;      // m
  double track = 0.23;        // m, between a foot's left and right wheels
  double max_speed = 0.15;    // m/s at the rim
  int encoder_ticks = 4096;   // per wheel revolution
  double stall_torque = 2.0;  // N m, the geared motor's limit at the wheel
  double friction = 0.7;      // Coulomb coefficient of the wheel's tread on steel
};

struct MagnetFacts {
  double length = 0.16;             // m, the array's face along the foot's x
  double width = 0.16;              // m, along the foot's y
  double force_contact_n = 200.0;   // N, attraction of one half of the array at 0 gap (F0)
  double gap_scale_m = 1.0e-3;      // m, g0 of F(g) = F0 / (1 + g / g0)^2
  double released_gap_m = 6.0e-3;   // m, where a released array is held (F = F0 / 49)
  double friction = 0.45;           // Coulomb coefficient of the array's face (steel on steel, dry)
};

struct MassFacts {
  double foot_kg = 1.8;    // each foot: body, wheels and their motors, the magnet array
  double link_kg = 0.25;   // each of the six arm links with its joint motor
  double camera_kg = 0.15; // the RGB-D camera and its mast, on foot A
};

struct RobotFacts {
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();  // camera mount, optical frame
  double footprint_length = 0.28;  // m, along the foot's x: what steel must support for a landing
  double footprint_width = 0.24;   // m
  Eigen::Vector3d foot_body{0.19, 0.21, 0.112};  // m, the foot's body box (length, width, height)
  WheelFacts wheels;
  MagnetFacts magnets;
  MassFacts masses;

  /// Total mass (kg).
  double total_mass_kg() const { return 2 * masses.foot_kg + 6 * masses.link_kg + masses.camera_kg; }
  /// F(g) of one half of an array (N).
  double magnet_force_n(double gap_m) const;
  /// Throws ParameterError naming the field and its value.
  void validate() const;
};

/// The `robot:` mapping of a robot file's text; `source` names it in errors. camera_mount and
/// foot_footprint are required, the other groups optional (defaults above). Validated.
RobotFacts parse_robot_facts(const std::string& yaml, const std::string& source);
RobotFacts load_robot_facts(const std::string& path);

}  // namespace ara::core
