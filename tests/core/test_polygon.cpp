#include "ara/core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace ara::core {
namespace {

using Eigen::Vector2d;

Polygon2 reversed(Polygon2 poly) {
  std::reverse(poly.begin(), poly.end());
  return poly;
}

// Axis-aligned rectangle, counter-clockwise.
Polygon2 rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// Regular n-gon inscribed in a circle of radius r, counter-clockwise.
Polygon2 ngon(const Vector2d& centre, double r, int n, double phase = 0.0) {
  Polygon2 poly;
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2.0 * std::numbers::pi * k / n;
    poly.emplace_back(centre + r * Vector2d(std::cos(a), std::sin(a)));
  }
  return poly;
}

double ngon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n); }

// L shape of area 3: a 2 x 2 square missing its top-right unit square.
Polygon2 l_shape() { return {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}; }

// Comb with `teeth` teeth of width 1 and height 3 on a base 1 high, teeth 1 apart; counter-clockwise.
Polygon2 comb(int teeth) {
  Polygon2 poly = {{0, 0}, {2.0 * teeth - 1, 0}};
  for (int t = teeth - 1; t >= 0; --t) {
    poly.emplace_back(2.0 * t + 1, 4);
    poly.emplace_back(2.0 * t, 4);
    if (t > 0) {
      poly.emplace_back(2.0 * t, 1);
      poly.emplace_back(2.0 * t - 1, 1);
    }
  }
  return poly;
}

double triangle_area(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  const Vector2d u = b - a;
  const Vector2d w = c - a;
  return 0.5 * (u.x() * w.y() - u.y() * w.x());
}

// Checks the triangulation of a valid region against properties that any correct one has.
void check_triangulation(const Region& region) {
  ASSERT_EQ(region.validity_error(), std::nullopt);
  const Triangulation tri = triangulate(region);

  std::size_t n_vertices = region.outline.size();
  for (const Polygon2& hole : region.holes) n_vertices += hole.size();
  ASSERT_EQ(tri.vertices.size(), n_vertices);
  std::size_t k = 0;
  for (const Vector2d& v : region.outline) EXPECT_EQ(tri.vertices[k++], v);
  for (const Polygon2& hole : region.holes) {
    for (const Vector2d& v : hole) EXPECT_EQ(tri.vertices[k++], v);
  }

  // Ear clipping keeps every vertex (collinear ones included) and each bridge adds two vertex copies.
  EXPECT_EQ(tri.triangles.size(), n_vertices + 2 * region.holes.size() - 2);

  double sum = 0.0;
  int bad_index = 0;
  int not_ccw = 0;
  int centroid_outside = 0;
  for (const auto& t : tri.triangles) {
    if (std::any_of(t.begin(), t.end(), [&](int i) { return i < 0 || i >= static_cast<int>(n_vertices); }) ||
        t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++bad_index;
      continue;
    }
    const Vector2d& a = tri.vertices[t[0]];
    const Vector2d& b = tri.vertices[t[1]];
    const Vector2d& c = tri.vertices[t[2]];
    const double ta = triangle_area(a, b, c);
    if (!(ta > 0.0)) ++not_ccw;
    if (!region.contains((a + b + c) / 3.0)) ++centroid_outside;
    sum += ta;
  }
  EXPECT_EQ(bad_index, 0);
  EXPECT_EQ(not_ccw, 0);
  EXPECT_EQ(centroid_outside, 0);
  EXPECT_NEAR(sum, region.area(), 1e-9 * region.area());
}

// --- areas -----------------------------------------------------------------------------------------

TEST(PolygonArea, SquaresAndTrianglesBothOrientations) {
  EXPECT_DOUBLE_EQ(signed_area(rect(0, 0, 1, 1)), 1.0);
  EXPECT_DOUBLE_EQ(signed_area(reversed(rect(0, 0, 1, 1))), -1.0);
  EXPECT_DOUBLE_EQ(signed_area(rect(1000, -500, 1003, -498)), 6.0);  // 3 x 2, far from the origin
  const Polygon2 tri = {{0, 0}, {4, 0}, {0, 3}};
  EXPECT_DOUBLE_EQ(signed_area(tri), 6.0);
  EXPECT_DOUBLE_EQ(signed_area(reversed(tri)), -6.0);
  EXPECT_DOUBLE_EQ(area(reversed(tri)), 6.0);
}

TEST(PolygonArea, LShape) {
  EXPECT_DOUBLE_EQ(area(l_shape()), 3.0);
  EXPECT_DOUBLE_EQ(area(reversed(l_shape())), 3.0);
  EXPECT_DOUBLE_EQ(area(comb(5)), 9.0 + 5 * 3.0);
}

TEST(PolygonArea, BadInputThrows) {
  EXPECT_THROW(signed_area({{0, 0}, {1, 0}}), std::invalid_argument);
  EXPECT_THROW(area({{0, 0}, {1, std::numeric_limits<double>::infinity()}, {0, 1}}), std::invalid_argument);
  try {
    signed_area({{0, 0}, {1, 0}, {1, 1}, {std::numeric_limits<double>::quiet_NaN(), 0.2}});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3 is not finite (nan, 0.2)"), std::string::npos) << e.what();
  }
}

// --- simplicity ------------------------------------------------------------------------------------

std::string error_of(const Polygon2& poly) { return simplicity_error(poly).value_or(""); }

// The outline's bounding box: an L-shaped outline with a hole (the hole does not matter), and none
// for an empty outline.
TEST(RegionBounds, TheOutlinesBoxAndEmptyWithoutOne) {
  ara::core::Region r;
  r.outline = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 3.0}, {0.0, 3.0}};
  r.holes = {{{0.2, 0.2}, {0.4, 0.2}, {0.4, 0.4}, {0.2, 0.4}}};
  const Eigen::AlignedBox2d b = r.bounds();
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector2d(2.0, 3.0)));
  r.outline.clear();
  EXPECT_TRUE(r.bounds().isEmpty());
}

TEST(PolygonSimplicity, ValidShapesReportNone) {
  EXPECT_EQ(simplicity_error(rect(0, 0, 1, 1)), std::nullopt);
  EXPECT_EQ(simplicity_error(reversed(rect(0, 0, 1, 1))), std::nullopt);
  EXPECT_EQ(simplicity_error({{0, 0}, {1, 0}, {0, 1}}), std::nullopt);
  EXPECT_EQ(simplicity_error(l_shape()), std::nullopt);
  EXPECT_EQ(simplicity_error(comb(4)), std::nullopt);
  EXPECT_EQ(simplicity_error(ngon({0, 0}, 1.0, 24)), std::nullopt);
  // Collinear vertices along an edge are allowed.
  EXPECT_EQ(simplicity_error({{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}}), std::nullopt);
}

TEST(PolygonSimplicity, BowTie) {
  const std::string e = error_of({{0, 0}, {1, 1}, {1, 0}, {0, 1}});
  EXPECT_NE(e.find("edges 0 (vertices 0-1) and 2 (vertices 2-3) cross"), std::string::npos) << e;
}

TEST(PolygonSimplicity, RepeatedVertex) {
  const std::string e = error_of({{0, 0}, {1, 0}, {1, 0}, {0, 1}});
  EXPECT_NE(e.find("edge 1 has zero length: vertex 2 repeats vertex 1"), std::string::npos) << e;
}

TEST(PolygonSimplicity, TooFewVertices) {
  const std::string e = error_of({{0, 0}, {1, 0}});
  EXPECT_NE(e.find("2 vertices"), std::string::npos) << e;
  EXPECT_NE(error_of({}), "");
}

TEST(PolygonSimplicity, NanVertex) {
  const std::string e = error_of({{0, 0}, {std::numeric_limits<double>::quiet_NaN(), 0.2}, {0, 1}});
  EXPECT_NE(e.find("vertex 1 is not finite (nan, 0.2)"), std::string::npos) << e;
}

TEST(PolygonSimplicity, NonAdjacentEdgesTouchAtAPoint) {
  // A notch from the top whose tip (vertex 4) rests on the bottom edge (edge 0).
  const std::string e = error_of({{0, 0}, {4, 0}, {4, 4}, {3, 4}, {2, 0}, {1, 4}, {0, 4}});
  EXPECT_NE(e.find("edges 0 (vertices 0-1) and 3 (vertices 3-4) touch"), std::string::npos) << e;
  // Two lobes pinched at one repeated (non-consecutive) vertex.
  EXPECT_NE(error_of({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}}).find("touch"), std::string::npos);
}

TEST(PolygonSimplicity, EdgesFoldingBack) {
  const std::string e = error_of({{0, 0}, {2, 0}, {1, 0}, {1, 1}});
  EXPECT_NE(e.find("fold back on each other at vertex 1"), std::string::npos) << e;
  EXPECT_NE(error_of({{0, 0}, {1, 0}, {2, 0}}), "");  // all collinear
}

// --- point queries ---------------------------------------------------------------------------------

TEST(PolygonQueries, ContainsAndDistanceOnUnitSquare) {
  for (const Polygon2& sq : {rect(0, 0, 1, 1), reversed(rect(0, 0, 1, 1))}) {
    EXPECT_TRUE(contains(sq, {0.5, 0.5}));
    EXPECT_TRUE(contains(sq, {0.01, 0.99}));
    EXPECT_FALSE(contains(sq, {2.0, 0.5}));
    EXPECT_FALSE(contains(sq, {-0.5, 0.5}));
    EXPECT_FALSE(contains(sq, {0.5, 1.0001}));
    EXPECT_DOUBLE_EQ(distance_to_boundary(sq, {0.5, 0.5}), 0.5);
    EXPECT_DOUBLE_EQ(distance_to_boundary(sq, {0.25, 0.5}), 0.25);
    EXPECT_DOUBLE_EQ(distance_to_boundary(sq, {2.0, 0.5}), 1.0);
    EXPECT_DOUBLE_EQ(distance_to_boundary(sq, {2.0, 2.0}), std::sqrt(2.0));
    EXPECT_NEAR(distance_to_boundary(sq, {1.0, 0.3}), 0.0, 1e-15);  // on an edge
  }
}

TEST(PolygonQueries, ContainsAndDistanceOnLShape) {
  const Polygon2 l = l_shape();
  EXPECT_TRUE(contains(l, {0.5, 1.5}));
  EXPECT_TRUE(contains(l, {1.5, 0.5}));
  EXPECT_FALSE(contains(l, {1.5, 1.5}));  // the missing square
  EXPECT_DOUBLE_EQ(distance_to_boundary(l, {1.5, 1.5}), 0.5);
  EXPECT_DOUBLE_EQ(distance_to_boundary(l, {0.5, 1.5}), 0.5);
  EXPECT_DOUBLE_EQ(distance_to_boundary(l, {0.75, 0.75}), std::sqrt(0.125));  // to the reflex corner (1, 1)
  // A ray through vertices (y = 1 passes the reflex corner) must still count correctly.
  EXPECT_TRUE(contains(l, {0.5, 1.0}));
  EXPECT_FALSE(contains(l, {2.5, 1.0}));
  EXPECT_THROW(contains(l, {std::numeric_limits<double>::quiet_NaN(), 0.0}), std::invalid_argument);
  EXPECT_THROW(distance_to_boundary({{0, 0}, {1, 0}}, {0, 0}), std::invalid_argument);
}

TEST(PolygonQueries, InsideAndOverlaps) {
  const Polygon2 big = rect(0, 0, 4, 4);
  const Polygon2 small = rect(1, 1, 2, 2);
  EXPECT_TRUE(inside(small, big));
  EXPECT_TRUE(inside(reversed(small), big));
  EXPECT_FALSE(inside(big, small));
  EXPECT_FALSE(inside(rect(0, 1, 1, 2), big));  // touches the outer edge from inside
  EXPECT_FALSE(inside(rect(3, 1, 5, 2), big));  // crosses it
  EXPECT_FALSE(inside(rect(5, 5, 6, 6), big));  // outside
  EXPECT_FALSE(inside(rect(1.5, 1.5, 1.8, 1.8), l_shape()));  // in the L's notch
  EXPECT_TRUE(inside(rect(0.2, 0.2, 0.8, 1.8), l_shape()));

  EXPECT_TRUE(overlaps(small, big));                     // contained
  EXPECT_TRUE(overlaps(big, small));                     // containing
  EXPECT_TRUE(overlaps(rect(3, 1, 5, 2), big));          // crossing
  EXPECT_TRUE(overlaps(rect(4, 1, 5, 2), big));          // sharing an edge
  EXPECT_TRUE(overlaps(rect(4, 4, 5, 5), big));          // sharing a corner
  EXPECT_FALSE(overlaps(rect(4.01, 1, 5, 2), big));      // a gap
  EXPECT_FALSE(overlaps(rect(1.2, 1.2, 1.8, 1.8), l_shape()));
}

// --- regions ---------------------------------------------------------------------------------------

TEST(RegionTest, AreaContainsDistance) {
  const Region r{rect(0, 0, 4, 3), {rect(1, 1, 2, 2), reversed(rect(2.5, 0.5, 3.5, 1.0))}};
  EXPECT_EQ(r.validity_error(), std::nullopt);
  EXPECT_DOUBLE_EQ(r.area(), 12.0 - 1.0 - 0.5);
  EXPECT_TRUE(r.contains({0.5, 0.5}));
  EXPECT_FALSE(r.contains({1.5, 1.5}));  // in hole 0
  EXPECT_FALSE(r.contains({3.0, 0.75}));  // in hole 1
  EXPECT_FALSE(r.contains({5.0, 1.0}));
  EXPECT_DOUBLE_EQ(r.distance_to_boundary({1.5, 1.5}), 0.5);
  EXPECT_DOUBLE_EQ(r.distance_to_boundary({0.5, 1.5}), 0.5);
  EXPECT_DOUBLE_EQ(r.distance_to_boundary({3.0, 2.0}), 1.0);
}

TEST(RegionTest, ValidityErrors) {
  const Polygon2 outline = rect(0, 0, 4, 4);
  const auto error = [](const Region& r) { return r.validity_error().value_or(""); };
  EXPECT_NE(error({outline, {rect(5, 5, 6, 6)}}).find("hole 0 is not inside the outline"), std::string::npos);
  EXPECT_NE(error({outline, {rect(1, 1, 2, 2), rect(3, 1, 5, 2)}}).find("hole 1 is not inside the outline"),
            std::string::npos);
  EXPECT_NE(error({outline, {rect(1, 1, 2, 2), rect(0, 3, 1, 4)}}).find("hole 1 is not inside"), std::string::npos);
  EXPECT_NE(error({outline, {rect(0.5, 0.5, 0.9, 0.9), rect(1, 1, 2, 2), rect(1.5, 1.5, 3, 3)}})
                .find("holes 1 and 2 overlap"),
            std::string::npos);
  EXPECT_NE(error({outline, {rect(1, 1, 3, 3), rect(1.5, 1.5, 2, 2)}}).find("holes 0 and 1 overlap"),
            std::string::npos);  // one hole inside another
  EXPECT_NE(error({outline, {rect(1, 1, 2, 2), {{1, 1}, {2, 2}, {2, 1}, {1, 2}}}}).find("hole 1 is not simple"),
            std::string::npos);
  EXPECT_NE(error({{{0, 0}, {1, 1}, {1, 0}, {0, 1}}, {}}).find("outline is not simple"), std::string::npos);
  EXPECT_EQ((Region{outline, {}}.validity_error()), std::nullopt);
}

// --- triangulation, fixed cases --------------------------------------------------------------------

TEST(Triangulate, SimpleShapes) {
  check_triangulation({{{0, 0}, {1, 0}, {0, 1}}, {}});
  check_triangulation({rect(0, 0, 1, 1), {}});
  check_triangulation({ngon({0, 0}, 1.0, 24), {}});
  check_triangulation({l_shape(), {}});
  // U shape.
  check_triangulation({{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}, {}});
}

TEST(Triangulate, SquareWithSquareHole) {
  const Region r{rect(0, 0, 4, 4), {rect(1, 1, 3, 3)}};
  EXPECT_DOUBLE_EQ(r.area(), 12.0);
  check_triangulation(r);
  EXPECT_EQ(triangulate(r).triangles.size(), 8u);
}

TEST(Triangulate, PlateWithTwentyBoltHoles) {
  Region plate{rect(0, 0, 1.5, 1.0), {}};
  const double radius = 0.04;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 5; ++col) plate.holes.push_back(ngon({0.25 + 0.25 * col, 0.125 + 0.25 * row}, radius, 24));
  }
  EXPECT_NEAR(plate.area(), 1.5 - 20 * ngon_area(radius, 24), 1e-12);
  check_triangulation(plate);
  EXPECT_EQ(triangulate(plate).triangles.size(), 4u + 20 * 24 + 2 * 20 - 2);
}

TEST(Triangulate, CombShapes) {
  check_triangulation({comb(6), {}});
  // A square hole in every tooth.
  Region r{comb(6), {}};
  for (int t = 0; t < 6; ++t) r.holes.push_back(rect(2.0 * t + 0.375, 2.375, 2.0 * t + 0.625, 2.625));
  EXPECT_DOUBLE_EQ(r.area(), 11.0 + 18.0 - 6 * 0.0625);
  check_triangulation(r);
}

TEST(Triangulate, CollinearVertices) {
  // A 2 x 2 square with a vertex every 0.5 along its edges, and a hole likewise subdivided.
  Polygon2 outline;
  Polygon2 hole;
  for (int side = 0; side < 4; ++side) {
    const Vector2d corner[4] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
    for (int k = 0; k < 4; ++k) outline.push_back(corner[side] + (corner[(side + 1) % 4] - corner[side]) * k / 4.0);
    for (int k = 0; k < 2; ++k) {
      hole.push_back(Vector2d(0.5, 0.5) + 0.5 * (corner[side] + (corner[(side + 1) % 4] - corner[side]) * k / 2.0));
    }
  }
  const Region r{outline, {hole}};
  EXPECT_DOUBLE_EQ(r.area(), 3.0);
  check_triangulation(r);
  EXPECT_EQ(triangulate(r).triangles.size(), 16u + 8u + 2u - 2u);
}

TEST(Triangulate, AlignedGridOfHoles) {
  // Holes in exact rows and columns: bridges pass exactly through collinear vertices.
  Region r{rect(0, 0, 6, 6), {}};
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) r.holes.push_back(rect(0.5 + i, 0.5 + j, 1.0 + i, 1.0 + j));
  }
  EXPECT_DOUBLE_EQ(r.area(), 36.0 - 25 * 0.25);
  check_triangulation(r);
  // Diamond holes, whose leftmost vertices line up with the neighbours' rightmost ones.
  Region d{rect(0, 0, 6, 6), {}};
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) d.holes.push_back(ngon({1.0 + i, 1.0 + j}, 0.25, 4));
  }
  check_triangulation(d);
}

TEST(Triangulate, ClockwiseInput) {
  const Region ccw{l_shape(), {rect(0.25, 0.25, 0.75, 0.75), ngon({1.5, 0.5}, 0.2, 12)}};
  Region cw{reversed(ccw.outline), {}};
  for (const Polygon2& hole : ccw.holes) cw.holes.push_back(reversed(hole));
  EXPECT_DOUBLE_EQ(cw.area(), ccw.area());
  check_triangulation(ccw);
  check_triangulation(cw);
  // Mixed: clockwise outline with counter-clockwise holes.
  check_triangulation({reversed(ccw.outline), ccw.holes});
}

TEST(Triangulate, InvalidRegionThrows) {
  const Polygon2 outline = rect(0, 0, 4, 4);
  EXPECT_THROW(triangulate({outline, {rect(5, 5, 6, 6)}}), std::invalid_argument);
  EXPECT_THROW(triangulate({outline, {rect(3, 1, 5, 2)}}), std::invalid_argument);
  EXPECT_THROW(triangulate({outline, {rect(1, 1, 2, 2), rect(1.5, 1.5, 3, 3)}}), std::invalid_argument);
  EXPECT_THROW(triangulate({{{0, 0}, {1, 1}, {1, 0}, {0, 1}}, {}}), std::invalid_argument);
  EXPECT_THROW(triangulate({{{0, 0}, {1, 0}}, {}}), std::invalid_argument);
  EXPECT_THROW(triangulate({outline, {{{1, 1}, {std::numeric_limits<double>::quiet_NaN(), 1}, {1, 2}}}}),
               std::invalid_argument);
}

// --- triangulation, random cases -------------------------------------------------------------------

struct Disc {
  Vector2d centre;
  double radius;
};

// Random region: a star-shaped (generally concave) outline around `centre` and holes (polygonal
// circles and rotated rectangles) accepted by rejection sampling on their circumscribed discs, which
// makes the region valid by construction. Orientations are random.
Region random_region(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const auto coin = [&] { return unit(rng) < 0.5; };

  const double scale = uniform(0.2, 5.0);
  const Vector2d centre(uniform(-100.0, 100.0), uniform(-100.0, 100.0));
  const int n = 3 + static_cast<int>(rng() % 40);
  Region region;
  for (int k = 0; k < n; ++k) {
    // Jittered angles stay increasing with gaps below pi, so the star polygon is simple.
    const double a = 2.0 * std::numbers::pi * (k + 0.8 * unit(rng)) / n;
    region.outline.emplace_back(centre + scale * uniform(0.3, 1.0) * Vector2d(std::cos(a), std::sin(a)));
  }
  if (coin()) region.outline = reversed(region.outline);

  std::vector<Disc> taken;
  const int wanted = static_cast<int>(rng() % 10);
  for (int attempt = 0; attempt < 400 && static_cast<int>(taken.size()) < wanted; ++attempt) {
    const Vector2d c = centre + scale * Vector2d(uniform(-1.0, 1.0), uniform(-1.0, 1.0));
    Polygon2 hole;
    double r = 0.0;
    if (coin()) {
      r = scale * uniform(0.02, 0.2);
      hole = ngon(c, r, 3 + static_cast<int>(rng() % 22), uniform(0.0, 1.0));
    } else {
      const double hw = scale * uniform(0.01, 0.15);
      const double hh = scale * uniform(0.01, 0.15);
      const double yaw = uniform(0.0, std::numbers::pi);
      const Eigen::Rotation2Dd rot(yaw);
      for (const Vector2d& corner : {Vector2d(-hw, -hh), Vector2d(hw, -hh), Vector2d(hw, hh), Vector2d(-hw, hh)}) {
        hole.emplace_back(c + rot * corner);
      }
      r = std::hypot(hw, hh);
    }
    if (!contains(region.outline, c) || distance_to_boundary(region.outline, c) <= 1.02 * r) continue;
    if (std::any_of(taken.begin(), taken.end(),
                    [&](const Disc& d) { return (d.centre - c).norm() <= 1.02 * (d.radius + r); })) {
      continue;
    }
    taken.push_back({c, r});
    region.holes.push_back(coin() ? reversed(hole) : hole);
  }
  return region;
}

TEST(Triangulate, RandomStarShapedRegionsWithHoles) {
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const Region region = random_region(rng);
    check_triangulation(region);
    if (HasFailure()) return;  // one seed's report is enough to debug
  }
}

TEST(Triangulate, RandomRegionsWithAHoleBreakingTheOutlineThrow) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    Region region = random_region(rng);
    // A hole around an outline vertex crosses the outline.
    region.holes.push_back(ngon(region.outline[rng() % region.outline.size()], 0.01, 8));
    EXPECT_THROW(triangulate(region), std::invalid_argument);
  }
}

}  // namespace
}  // namespace ara::core
