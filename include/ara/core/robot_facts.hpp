#pragma once
// The robot's facts that the paper leaves out (config/robot.yaml): one struct, read once, used by
// perception (the footprint), planning (the footprint, the camera), control (the wheels) and the
// simulation (everything, masses included). SI units.
#include <array>
#include <string>

#include <Eigen/Geometry>
#include "ara/core/params.hpp"

namespace ara::core {

class YamlMap;

struct WheelFacts {
  double radius = 0.025;
  double track = 0.23;
  double max_speed = 0.15;
  int encoder_ticks = 4096;
  double stall_torque = 2.0;
  double friction = 0.7;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, radius, "m", "");
    ARA_PARAM(v, track, "m", "between a foot's left and right wheels");
    ARA_PARAM(v, max_speed, "m/s", "at the rim");
    ARA_PARAM(v, encoder_ticks, "", "per wheel revolution");
    ARA_PARAM(v, stall_torque, "N m", "the geared motor's limit at the wheel");
    ARA_PARAM(v, friction, "", "Coulomb coefficient of the wheel's tread on steel");
  }
};

struct MagnetFacts {
  double length = 0.16;
  double width = 0.16;
  double force_contact_n = 200.0;
  double gap_scale_m = 1.0e-3;
  double released_gap_m = 6.0e-3;
  double friction = 0.45;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, length, "m", "the array's face along the foot's x");
    ARA_PARAM(v, width, "m", "along the foot's y");
    ARA_PARAM(v, force_contact_n, "N", "attraction of one half of the array at 0 gap (F0)");
    ARA_PARAM(v, gap_scale_m, "m", "g0 of F(g) = F0 / (1 + g / g0)^2");
    ARA_PARAM(v, released_gap_m, "m", "where a released array is held (F = F0 / 49)");
    ARA_PARAM(v, friction, "", "Coulomb coefficient of the array's face (steel on steel, dry)");
  }
};

struct MassFacts {
  double foot_kg = 1.8;
  double link_kg = 0.25;
  double camera_kg = 0.15;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, foot_kg, "kg", "each foot: body, wheels and their motors, the magnet array");
    ARA_PARAM(v, link_kg, "kg", "each of the six arm links with its joint motor");
    ARA_PARAM(v, camera_kg, "kg", "the RGB-D camera and its mast, on foot A");
  }
};

struct RobotFacts {
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();  // camera mount, optical frame
  double footprint_length = 0.28;  // m, along the foot's x: what steel must support for a landing
  double footprint_width = 0.24;   // m
  Eigen::Vector3d foot_body{0.19, 0.21, 0.112};  // m, the foot's body box (length, width, height)
  WheelFacts wheels;
  MagnetFacts magnets;
  MassFacts masses;

  template <class V>
  void visit(V& v) {
    v("camera_mount", T_base_camera, "", "T_base_camera of the RGB-D camera's optical frame (z forward, x right, y down); base: on the standing foot's sole, z along the normal, x forward");
    std::array<double, 2> foot_footprint{footprint_length, footprint_width};
    ARA_PARAM(v, foot_footprint, "m", "length x width that steel must support for a landing");
    footprint_length = foot_footprint[0];
    footprint_width = foot_footprint[1];
    ARA_PARAM(v, foot_body, "m", "the foot's body box (length, width, height)");
    ARA_PARAM(v, wheels, "", "");
    ARA_PARAM(v, magnets, "", "");
    ARA_PARAM(v, masses, "", "");
  }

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
