#include "ara/world/builders.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "ara/core/pose.hpp"

namespace ara::world {
namespace {
// Derived members get their own corrosion seed so that patterns differ between faces.
std::optional<Corrosion> derive(const std::optional<Corrosion>& c, std::uint64_t salt) {
  if (!c) return std::nullopt;
  Corrosion d = *c;
  d.seed = c->seed * 0x9E3779B97F4A7C15ull + salt;
  return d;
}
}  // namespace

core::Polygon2 rectangle(const Eigen::Vector2d& c, const Eigen::Vector2d& size) {
  const Eigen::Vector2d h = size / 2;
  return {{c.x() - h.x(), c.y() - h.y()}, {c.x() + h.x(), c.y() - h.y()}, {c.x() + h.x(), c.y() + h.y()},
          {c.x() - h.x(), c.y() + h.y()}};
}

core::Polygon2 circle(const Eigen::Vector2d& c, double radius, int segments) {
  core::Polygon2 poly;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    poly.emplace_back(c.x() + radius * std::cos(a), c.y() + radius * std::sin(a));
  }
  return poly;
}

Member plate(const std::string& name, const Eigen::Isometry3d& pose, double length, double width, double thickness,
             std::vector<core::Polygon2> holes, std::optional<Corrosion> corrosion) {
  Member m;
  m.name = name;
  m.pose = pose;
  m.face.outline = rectangle({0, 0}, {length, width});
  m.face.holes = std::move(holes);
  m.thickness = thickness;
  m.corrosion = corrosion;
  return m;
}

std::vector<core::Polygon2> bolt_pattern(const Eigen::Vector2d& centre, int rows, int cols, double pitch,
                                         double diameter) {
  std::vector<core::Polygon2> holes;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      holes.push_back(circle(centre + Eigen::Vector2d((c - (cols - 1) / 2.0) * pitch, (r - (rows - 1) / 2.0) * pitch),
                             diameter / 2));
  return holes;
}

std::vector<Member> i_girder(const std::string& name, const Eigen::Isometry3d& pose, const IGirder& g,
                             std::optional<Corrosion> corrosion) {
  const double half_pi = std::numbers::pi / 2;
  std::vector<Member> out;
  out.push_back(plate(name + "/top_flange", pose, g.length, g.flange_width, g.flange_thickness, {}, derive(corrosion, 1)));
  // Web: normal +y (Rx(-pi/2) maps member z to +y, member y to -z); spans between the flanges.
  const double web_height = g.depth - 2 * g.flange_thickness;
  const Eigen::Isometry3d web_pose =
      pose * core::pose_from_xyz_rpy({0, g.web_thickness / 2, -g.flange_thickness - web_height / 2}, {-half_pi, 0, 0});
  out.push_back(plate(name + "/web", web_pose, g.length, web_height, g.web_thickness, {}, derive(corrosion, 2)));
  const Eigen::Isometry3d bottom_pose = pose * core::pose_from_xyz_rpy({0, 0, -g.depth + g.flange_thickness}, {0, 0, 0});
  out.push_back(
      plate(name + "/bottom_flange", bottom_pose, g.length, g.flange_width, g.flange_thickness, {}, derive(corrosion, 3)));
  return out;
}

std::vector<Member> l_angle(const std::string& name, const Eigen::Isometry3d& pose, double length, double leg_a,
                            double leg_b, double thickness, std::optional<Corrosion> corrosion) {
  const double half_pi = std::numbers::pi / 2;
  std::vector<Member> out;
  out.push_back(plate(name + "/leg_a", pose * core::pose_from_xyz_rpy({0, leg_a / 2, 0}, {0, 0, 0}), length, leg_a,
                      thickness, {}, derive(corrosion, 1)));
  // Leg B: outer face towards -y (Rx(pi/2) maps member z to -y, member y to +z).
  out.push_back(plate(name + "/leg_b", pose * core::pose_from_xyz_rpy({0, 0, leg_b / 2}, {half_pi, 0, 0}), length,
                      leg_b, thickness, {}, derive(corrosion, 2)));
  return out;
}

Member stiffener(const std::string& name, const Eigen::Isometry3d& pose, double height, double width,
                 double thickness) {
  // Face towards +x: Ry(pi/2) maps member z to +x and member x to -z.
  const Eigen::Isometry3d p =
      pose * core::pose_from_xyz_rpy({thickness / 2, 0, -height / 2}, {0, std::numbers::pi / 2, 0});
  return plate(name, p, height, width, thickness);
}

}  // namespace ara::world
