#pragma once
// Builders for the shapes of a steel bridge. Every shape is made of plate members (world.hpp).
#include <optional>
#include <string>
#include <vector>

#include "ara/world/world.hpp"

namespace ara::world {

/// Rectangle centred on `centre` with side lengths `size` (m), counter-clockwise.
core::Polygon2 rectangle(const Eigen::Vector2d& centre, const Eigen::Vector2d& size);
/// Regular polygon approximating a circle of `radius` (m) with `segments` vertices.
core::Polygon2 circle(const Eigen::Vector2d& centre, double radius, int segments = 24);

/// Rectangular plate of length (x) by width (y), centred on its frame, top face at z = 0.
Member plate(const std::string& name, const Eigen::Isometry3d& pose, double length, double width, double thickness,
             std::vector<core::Polygon2> holes = {}, std::optional<Corrosion> corrosion = std::nullopt);

/// A grid of `rows` x `cols` circular bolt holes of `diameter`, centred on `centre`, `pitch` apart (m).
std::vector<core::Polygon2> bolt_pattern(const Eigen::Vector2d& centre, int rows, int cols, double pitch,
                                         double diameter);

struct IGirder {
  double length = 1.2;             // m, along x
  double flange_width = 0.3;       // m
  double depth = 0.4;              // m, outer top to outer bottom
  double flange_thickness = 0.015; // m
  double web_thickness = 0.01;     // m
};
/// I-girder along x; frame origin on the top flange's top face, centred. Members: <name>/top_flange,
/// <name>/web (outer face towards +y), <name>/bottom_flange (top face = the flange's inner face).
std::vector<Member> i_girder(const std::string& name, const Eigen::Isometry3d& pose, const IGirder& g,
                             std::optional<Corrosion> corrosion = std::nullopt);

/// L-angle along x: leg A lies in the frame's x-y plane (y in [0, leg_a], top face z = 0), leg B stands
/// on it along +z at y in [0, thickness] with its outer face towards -y.
std::vector<Member> l_angle(const std::string& name, const Eigen::Isometry3d& pose, double length, double leg_a,
                            double leg_b, double thickness, std::optional<Corrosion> corrosion = std::nullopt);

/// Vertical stiffener plate in the frame's y-z plane (face towards +x), `width` along y centred,
/// `height` down from z = 0 (m).
Member stiffener(const std::string& name, const Eigen::Isometry3d& pose, double height, double width,
                 double thickness);

}  // namespace ara::world
