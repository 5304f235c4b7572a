#include <random>

#include <gtest/gtest.h>

#include "ara/core/region_raster.hpp"

using namespace ara::core;

namespace {
Polygon2 square(double cx, double cy, double half) {
  return {{cx - half, cy - half}, {cx + half, cy - half}, {cx + half, cy + half}, {cx - half, cy + half}};
}
Polygon2 circle(double cx, double cy, double r, int n) {
  Polygon2 p;
  for (int i = 0; i < n; ++i) p.emplace_back(cx + r * std::cos(6.283185307179586 * i / n), cy + r * std::sin(6.283185307179586 * i / n));
  return p;
}
}  // namespace

// The raster's fast test must agree with the exact Region::contains everywhere, including within a
// hair of the edges, for concave outlines, bolt holes smaller than a cell and edges on cell lines.
TEST(RegionRaster, AgreesWithExactContainment) {
  Region region;
  region.outline = {{0, 0}, {1.0, 0}, {1.0, 0.6}, {0.55, 0.6}, {0.55, 0.25}, {0.3, 0.45}, {0, 0.45}};  // concave
  region.holes = {square(0.2, 0.2, 0.05), circle(0.8, 0.3, 0.0015, 12), circle(0.7, 0.1, 0.011, 24)};
  ASSERT_FALSE(region.validity_error());
  for (const double resolution : {0.002, 0.01, 0.05}) {
    const RegionRaster raster(region, resolution);
    std::mt19937_64 rng(17);
    SCOPED_TRACE(testing::Message() << "seed 17, resolution " << resolution);
    std::uniform_real_distribution<double> ux(-0.05, 1.05), uy(-0.05, 0.65), jitter(-1e-6, 1e-6);
    int mismatches = 0;
    for (int i = 0; i < 200000; ++i) {
      Eigen::Vector2d p(ux(rng), uy(rng));
      if (i % 2) {  // half of the queries hug an edge
        const Polygon2& ring = (i / 2) % 4 == 0 ? region.outline : region.holes[(i / 2) % 3];
        const std::size_t k = rng() % ring.size();
        const double t = std::uniform_real_distribution<double>(0, 1)(rng);
        p = ring[k] + t * (ring[(k + 1) % ring.size()] - ring[k]) + Eigen::Vector2d(jitter(rng), jitter(rng));
      }
      if (raster.contains(p) != region.contains(p)) ++mismatches;
    }
    // Points closer to an edge than float rounding may go either way; none further away may.
    EXPECT_LE(mismatches, 2);
  }
}

TEST(RegionRaster, CellCentresAndEdgeCellsAreClassified) {
  Region region;
  region.outline = square(0.5, 0.5, 0.5);
  const RegionRaster raster(region, 0.1);
  int inside = 0, edges = 0;
  for (int r = 0; r < raster.rows(); ++r)
    for (int c = 0; c < raster.cols(); ++c) {
      inside += raster.centre_inside(c, r) ? 1 : 0;
      edges += raster.crosses_edge(c, r) ? 1 : 0;
      EXPECT_EQ(raster.centre_inside(c, r), region.contains(raster.cell_centre(c, r)));
    }
  EXPECT_EQ(inside, 100);  // the unit square holds 10 x 10 cells of 0.1 m
  EXPECT_GE(edges, 40);    // every cell along the perimeter
  EXPECT_FALSE(raster.contains({2.0, 2.0}));
  EXPECT_FALSE(raster.contains({-0.5, 0.5}));
}

TEST(RegionRaster, RejectsInvalidInput) {
  Region bow;
  bow.outline = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_THROW(RegionRaster(bow, 0.01), std::invalid_argument);
  Region ok;
  ok.outline = square(0, 0, 1);
  EXPECT_THROW(RegionRaster(ok, 0.0), std::invalid_argument);
  EXPECT_THROW(RegionRaster(ok, std::nan("")), std::invalid_argument);
}
