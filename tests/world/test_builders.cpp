#include <numbers>

#include <gtest/gtest.h>

#include "ara/core/pose.hpp"
#include "ara/world/builders.hpp"

using namespace ara;

namespace {
const world::Member& find(const std::vector<world::Member>& ms, const std::string& name) {
  for (const auto& m : ms)
    if (m.name == name) return m;
  throw std::runtime_error("no member " + name);
}
}  // namespace

TEST(Builders, PlateIsCentredWithTopFaceAtZero) {
  const auto m = world::plate("p", core::pose_from_xyz_rpy({1, 2, 3}, {0, 0, 0}), 0.4, 0.2, 0.01);
  EXPECT_NEAR(m.face.area(), 0.08, 1e-12);
  EXPECT_TRUE(world::on_top_face(m, {1.19, 2.09, 3.0}));
  EXPECT_FALSE(world::on_top_face(m, {1.21, 2.0, 3.0}));
}

TEST(Builders, IGirderFacesAreWhereTheDimensionsPutThem) {
  world::IGirder g;
  g.length = 1.0, g.flange_width = 0.3, g.depth = 0.4, g.flange_thickness = 0.02, g.web_thickness = 0.01;
  const auto ms = world::i_girder("g", Eigen::Isometry3d::Identity(), g);
  ASSERT_EQ(ms.size(), 3u);
  const auto& top = find(ms, "g/top_flange");
  const auto& web = find(ms, "g/web");
  const auto& bottom = find(ms, "g/bottom_flange");
  EXPECT_TRUE(world::on_top_face(top, {0.4, 0.14, 0.0}));
  EXPECT_FALSE(world::on_top_face(top, {0.4, 0.16, 0.0}));
  // The web's outer face is the plane y = +web/2, between the flanges' inner faces.
  EXPECT_TRUE(world::on_top_face(web, {0.0, 0.005, -0.021}, 1e-9));
  EXPECT_TRUE(world::on_top_face(web, {0.0, 0.005, -0.379}, 1e-9));
  EXPECT_FALSE(world::on_top_face(web, {0.0, 0.005, -0.019}, 1e-9));
  EXPECT_NEAR((web.pose.linear().col(2) - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  // The bottom flange's top face is the inner face, at -depth + flange thickness.
  EXPECT_TRUE(world::on_top_face(bottom, {0.0, 0.1, -0.38}, 1e-9));
  EXPECT_NEAR(bottom.thickness, 0.02, 1e-15);
}

TEST(Builders, LAngleAndStiffener) {
  const auto legs = world::l_angle("l", Eigen::Isometry3d::Identity(), 0.5, 0.1, 0.08, 0.006);
  ASSERT_EQ(legs.size(), 2u);
  EXPECT_TRUE(world::on_top_face(legs[0], {0.2, 0.09, 0.0}, 1e-9));
  EXPECT_TRUE(world::on_top_face(legs[1], {0.2, 0.0, 0.07}, 1e-9));  // outer face of leg B is y = 0
  EXPECT_NEAR((legs[1].pose.linear().col(2) + Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  const auto s = world::stiffener("s", Eigen::Isometry3d::Identity(), 0.3, 0.1, 0.01);
  EXPECT_TRUE(world::on_top_face(s, {0.005, 0.04, -0.29}, 1e-9));   // face towards +x at x = t/2
  EXPECT_FALSE(world::on_top_face(s, {0.005, 0.04, 0.01}, 1e-9));
}

TEST(Builders, BoltPatternHoles) {
  const auto holes = world::bolt_pattern({0.1, 0.0}, 2, 3, 0.05, 0.02);
  ASSERT_EQ(holes.size(), 6u);
  auto plate = world::plate("p", Eigen::Isometry3d::Identity(), 0.4, 0.2, 0.01, holes);
  EXPECT_FALSE(plate.face.validity_error());
  EXPECT_FALSE(world::on_top_face(plate, {0.05, -0.025, 0}));  // a hole centre
  EXPECT_FALSE(world::on_top_face(plate, {0.15, 0.025, 0}));
  EXPECT_TRUE(world::on_top_face(plate, {0.1, 0.0, 0}));       // between holes
  const double circle_area = 24 * 0.5 * 0.01 * 0.01 * std::sin(2 * std::numbers::pi / 24);
  EXPECT_NEAR(plate.face.area(), 0.08 - 6 * circle_area, 1e-12);
}
