// Tests of the paper's Algorithm 1 (boundary) and Algorithm 2 (area check) against synthetic plates
// whose outline, holes and true answer are known by construction.
#include "ara/core/error.hpp"
#include "ara/perception/paper_area.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace ara::perception {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3f;
using Polygon = std::vector<Vector2d>;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// ---- Ground-truth geometry in the plate's own frame (plate in its z = 0 plane). ----

struct Region {
  Polygon outer;
  std::vector<Polygon> holes;
};

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Polygon circle(const Vector2d& c, double r, int segments = 96) {
  Polygon poly;
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    poly.emplace_back(c + r * Vector2d(std::cos(a), std::sin(a)));
  }
  return poly;
}

// L shape: a long bottom arm and a left arm, both `arm` wide, of outer size sx x sy.
Polygon l_shape(double sx, double sy, double arm) {
  return {{0, 0}, {sx, 0}, {sx, arm}, {arm, arm}, {arm, sy}, {0, sy}};
}

double segment_distance(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + s * ab - p).norm();
}

double outline_distance(const Vector2d& p, const Polygon& poly) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < poly.size(); ++k)
    d = std::min(d, segment_distance(p, poly[k], poly[(k + 1) % poly.size()]));
  return d;
}

bool strictly_inside(const Vector2d& p, const Polygon& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vector2d& a = poly[i];
    const Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in && outline_distance(p, poly) > 1e-9;
}

// On steel: inside the outer outline (edge included) and not strictly inside a hole.
bool on_steel(const Vector2d& p, const Region& region, double margin = 0.0) {
  const bool in_outer = strictly_inside(p, region.outer) || outline_distance(p, region.outer) <= 1e-9;
  if (!in_outer && outline_distance(p, region.outer) > margin) return false;
  for (const Polygon& hole : region.holes) {
    if (strictly_inside(p, hole) && outline_distance(p, hole) > margin) return false;
  }
  return true;
}

// Grid of `spacing` over the region, mapped into the cloud frame by T_cloud_plate; optional in-plane
// jitter (uniform +-jitter) and normal noise (Gaussian sigma), both from the seeded rng.
Points make_cloud(const Region& region, double spacing, const Isometry3d& T_cloud_plate, std::mt19937* rng = nullptr,
                  double jitter = 0.0, double noise = 0.0) {
  Vector2d lo = region.outer[0];
  Vector2d hi = region.outer[0];
  for (const Vector2d& p : region.outer) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::uniform_real_distribution<double> uni(-jitter, jitter);
  std::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
  Points cloud;
  const int i0 = static_cast<int>(std::floor(lo.x() / spacing + 1e-9));
  const int i1 = static_cast<int>(std::ceil(hi.x() / spacing - 1e-9));
  const int j0 = static_cast<int>(std::floor(lo.y() / spacing + 1e-9));
  const int j1 = static_cast<int>(std::ceil(hi.y() / spacing - 1e-9));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Vector2d q(i * spacing, j * spacing);
      if (!on_steel(q, region)) continue;
      Vector3d p(q.x(), q.y(), 0.0);
      if (rng != nullptr && jitter > 0.0) p += Vector3d(uni(*rng), uni(*rng), 0.0);
      if (rng != nullptr && noise > 0.0) p.z() += gauss(*rng);
      cloud.push_back((T_cloud_plate * p).cast<float>());
    }
  }
  return cloud;
}

Vector2d to_plate(const Isometry3d& T_cloud_plate, const Vector3f& p) {
  return (T_cloud_plate.inverse() * p.cast<double>()).head<2>();
}

// A fixed, clearly tilted plate pose in front of a camera.
Isometry3d tilted_pose() {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.3, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.35, Vector3d::UnitY()) *
                Eigen::AngleAxisd(0.5, Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Vector3d(0.05, -0.02, 0.6);
  return T;
}

Isometry3d random_pose(std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  q.normalize();
  Isometry3d T = Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Vector3d(gauss(rng), gauss(rng), gauss(rng)) * 0.3;
  return T;
}

double max_distance_to_outlines(const Points& boundary, const Isometry3d& T, const std::vector<Polygon>& outlines) {
  double worst = 0.0;
  for (const Vector3f& p : boundary) {
    const Vector2d q = to_plate(T, p);
    double d = std::numeric_limits<double>::infinity();
    for (const Polygon& poly : outlines) d = std::min(d, outline_distance(q, poly));
    worst = std::max(worst, d);
  }
  return worst;
}

// Coverage of the edges (a -> b) of `edges`: every sample every 1 cm along an edge has a boundary point
// within alpha / max_axis |d_axis| + slack, where d is the edge's direction in the cloud frame. Why:
// slicing along the axis most aligned with the edge cuts it into intervals of that length, each slice
// crossing the edge puts one of its two farthest points on it, so a sample is within one interval of
// a boundary point; `slack` covers the grid and jitter. Returns the worst distance / bound ratio, and
// the worst distance in *worst_gap when given.
double coverage_ratio(const Points& boundary, const Isometry3d& T,
                      const std::vector<std::pair<Vector2d, Vector2d>>& edges, double alpha, double slack,
                      double* worst_gap = nullptr) {
  std::vector<Vector2d> found;
  for (const Vector3f& p : boundary) found.push_back(to_plate(T, p));
  double worst = 0.0;
  for (const auto& [a, b] : edges) {
    const Vector3d d = T.linear() * Vector3d((b - a).x(), (b - a).y(), 0.0).normalized();
    const double bound = alpha / d.cwiseAbs().maxCoeff() + slack;
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
    for (int s = 0; s <= samples; ++s) {
      const Vector2d q = a + (b - a) * (static_cast<double>(s) / samples);
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vector2d& f : found) nearest = std::min(nearest, (f - q).norm());
      worst = std::max(worst, nearest / bound);
      if (worst_gap != nullptr) *worst_gap = std::max(*worst_gap, nearest);
    }
  }
  return worst;
}

std::vector<std::pair<Vector2d, Vector2d>> edges_of(const Polygon& poly) {
  std::vector<std::pair<Vector2d, Vector2d>> edges;
  for (std::size_t k = 0; k < poly.size(); ++k) edges.emplace_back(poly[k], poly[(k + 1) % poly.size()]);
  return edges;
}

// Reference Algorithm 1 by brute force in 3D, same slice convention (slice i centred at d_min + i alpha,
// half-open): indices of the boundary points among the finite input points.
std::set<int> brute_force_boundary(const Points& pts, double alpha) {
  std::set<int> out;
  std::vector<int> valid;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
    if (pts[i].allFinite()) valid.push_back(i);
  }
  if (valid.size() < 3) return out;
  for (int axis = 0; axis < 3; ++axis) {
    double lo = std::numeric_limits<double>::infinity();
    for (const int i : valid) lo = std::min(lo, static_cast<double>(pts[i][axis]));
    std::map<double, std::vector<int>> slices;
    for (const int i : valid) slices[std::floor((pts[i][axis] - lo) / alpha + 0.5)].push_back(i);
    for (const auto& [key, members] : slices) {
      double best = -1.0;
      std::pair<int, int> pair{members[0], members[0]};
      for (std::size_t a = 0; a < members.size(); ++a) {
        for (std::size_t b = a + 1; b < members.size(); ++b) {
          const double d = (pts[members[a]].cast<double>() - pts[members[b]].cast<double>()).squaredNorm();
          if (d > best) {
            best = d;
            pair = {members[a], members[b]};
          }
        }
      }
      out.insert(pair.first);
      out.insert(pair.second);
    }
  }
  return out;
}

std::set<int> indices_in(const Points& all, const Points& subset) {
  std::set<int> out;
  for (const Vector3f& p : subset) {
    for (int i = 0; i < static_cast<int>(all.size()); ++i) {
      if (all[i] == p) {
        out.insert(i);
        break;
      }
    }
  }
  return out;
}

Points random_plate_points(std::mt19937& rng, int count, double sx, double sy, const Isometry3d& T) {
  std::uniform_real_distribution<double> ux(-sx / 2, sx / 2);
  std::uniform_real_distribution<double> uy(-sy / 2, sy / 2);
  Points pts;
  for (int k = 0; k < count; ++k) pts.push_back((T * Vector3d(ux(rng), uy(rng), 0.0)).cast<float>());
  return pts;
}

// ---- Algorithm 1 ----

TEST(PaperBoundary, RectangleInTiltedPlaneLiesOnAndCoversOutline) {
  const double cell = 0.005;
  const Region plate{rect(-0.3, -0.2, 0.3, 0.2), {}};
  const Isometry3d T = tilted_pose();
  const Points cloud = make_cloud(plate, cell, T);
  ASSERT_EQ(cloud.size(), 121u * 81u);
  const Points boundary = estimate_boundary(cloud, BoundaryParams{});
  std::printf("rectangle 0.6 x 0.4 m, %zu points -> %zu boundary points\n", cloud.size(), boundary.size());
  ASSERT_GE(boundary.size(), 50u);
  // Each slice's farthest points are grid points on the edge rows, so within one cell of the outline.
  EXPECT_LE(max_distance_to_outlines(boundary, T, {plate.outer}), cell);
  double gap = 0.0;
  const double ratio = coverage_ratio(boundary, T, edges_of(plate.outer), 0.02, 1.5 * cell, &gap);
  std::printf("coverage: worst distance from the outline to a boundary point %.4f m (%.2f of its bound)\n", gap, ratio);
  EXPECT_LE(ratio, 1.0);
  EXPECT_LE(gap, 0.025);  // for this pose every bound is below 2.5 cm
  // The four corners are extremes of some slice.
  for (const Vector2d& corner : plate.outer) {
    double nearest = 1e9;
    for (const Vector3f& p : boundary) nearest = std::min(nearest, (to_plate(T, p) - corner).norm());
    EXPECT_LE(nearest, 1.5 * cell) << "corner " << corner.transpose();
  }
}

TEST(PaperBoundary, RandomPosesJitterAndNoise) {
  const double cell = 0.005;
  const double jitter = 0.001;
  const Region plate{rect(-0.3, -0.2, 0.3, 0.2), {}};
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const Isometry3d T = random_pose(rng);
    const Points cloud = make_cloud(plate, cell, T, &rng, jitter, 0.001);
    const Points boundary = estimate_boundary(cloud, BoundaryParams{});
    // Jittered points near the edge rows: within a cell plus the jitter of the outline.
    EXPECT_LE(max_distance_to_outlines(boundary, T, {plate.outer}), cell + 2.0 * jitter);
    EXPECT_LE(coverage_ratio(boundary, T, edges_of(plate.outer), 0.02, 1.5 * cell + 2.0 * jitter), 1.0);
  }
}

TEST(PaperBoundary, OutputIsDeduplicatedSubsetOfInput) {
  const Region plate{rect(-0.3, -0.2, 0.3, 0.2), {}};
  const Isometry3d T = tilted_pose();
  const Points cloud = make_cloud(plate, 0.005, T);
  const Points boundary = estimate_boundary(cloud, BoundaryParams{});
  std::set<std::vector<float>> seen;
  for (const Vector3f& p : boundary) {
    EXPECT_TRUE(seen.insert({p.x(), p.y(), p.z()}).second) << "duplicate " << p.transpose();
    EXPECT_NE(std::find(cloud.begin(), cloud.end(), p), cloud.end());
  }
}

// Exactness: the result equals brute force over every slice (3D distances) on random planar points
// (no ties), including the first half slice at d_min and the last one at d_max.
TEST(PaperBoundary, EqualsBruteForceOnRandomPlanarPoints) {
  for (const unsigned seed : {11u, 12u, 13u, 14u, 15u, 16u, 17u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    Isometry3d T = random_pose(rng);
    // Seeds 16, 17: a plane facing the z axis (one wide z slice: the convex-hull path) and one
    // standing along it.
    if (seed == 16) T.linear() = Eigen::AngleAxisd(0.4, Vector3d::UnitZ()).toRotationMatrix();
    if (seed == 17) T.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitX()).toRotationMatrix();
    const Points pts = random_plate_points(rng, 1500, 0.6, 0.4, T);
    for (const double alpha : {0.02, 0.05, 0.013}) {
      SCOPED_TRACE("alpha " + std::to_string(alpha));
      const Points boundary = estimate_boundary(pts, BoundaryParams{alpha});
      EXPECT_EQ(indices_in(pts, boundary), brute_force_boundary(pts, alpha));
      EXPECT_EQ(indices_in(pts, boundary).size(), boundary.size());
    }
  }
}

// Few points over a long range take the sparse-slice path; same result as brute force.
TEST(PaperBoundary, SparseFarApartClustersEqualBruteForce) {
  const unsigned seed = 21;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  Isometry3d T = Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.2, Vector3d::UnitX()).toRotationMatrix();
  Points pts = random_plate_points(rng, 200, 0.3, 0.3, T);
  Isometry3d far = T;
  far.translation() = Vector3d(1000.0, 0.0, 0.0);
  for (const Vector3f& p : random_plate_points(rng, 200, 0.3, 0.3, far)) pts.push_back(p);
  const Points boundary = estimate_boundary(pts, BoundaryParams{});
  EXPECT_EQ(indices_in(pts, boundary), brute_force_boundary(pts, 0.02));
}

// Choice: slices start at i = 0 (the paper starts at 1). The lone point at x = 0.009 lies in the first
// half slice [d_min, d_min + alpha_s/2) and is extreme in no other slice; with i from 1 it is lost.
TEST(PaperBoundary, FirstHalfSliceAtDMinIsIncluded) {
  Points pts{{0.0f, 0.0f, 0.0f}, {0.009f, 0.004f, 0.0f}};
  for (int k = 0; k <= 100; ++k) pts.push_back({0.02f + 0.005f * k, 0.002f, 0.0f});
  const Points boundary = estimate_boundary(pts, BoundaryParams{});
  EXPECT_NE(std::find(boundary.begin(), boundary.end(), Vector3f(0.009f, 0.004f, 0.0f)), boundary.end());
  EXPECT_NE(std::find(boundary.begin(), boundary.end(), pts.back()), boundary.end());  // d_max end
}

TEST(PaperBoundary, LShapeTiltedPointsOnOutline) {
  const double cell = 0.005;
  const Region ell{l_shape(0.6, 0.5, 0.2), {}};
  const Isometry3d T = tilted_pose();
  const Points boundary = estimate_boundary(make_cloud(ell, cell, T), BoundaryParams{});
  ASSERT_GE(boundary.size(), 40u);
  EXPECT_LE(max_distance_to_outlines(boundary, T, {ell.outer}), cell);
  // Edges on the L's convex hull are covered; the two inner edges need not be, since a slice crossing
  // the notch keeps only its two extreme points.
  const Polygon& o = ell.outer;
  EXPECT_LE(coverage_ratio(boundary, T, {{o[0], o[1]}, {o[1], o[2]}, {o[4], o[5]}, {o[5], o[0]}}, 0.02, 1.5 * cell),
            1.0);
}

TEST(PaperBoundary, LShapeAlignedWithSlicingCoversInnerEdgesToo) {
  const double cell = 0.005;
  const Region ell{l_shape(0.6, 0.5, 0.2), {}};
  Isometry3d T = Isometry3d::Identity();
  T.translation() = Vector3d(-0.3, -0.25, 0.6);  // plate in a z = const plane, edges along x and y
  const Points boundary = estimate_boundary(make_cloud(ell, cell, T), BoundaryParams{});
  EXPECT_LE(max_distance_to_outlines(boundary, T, {ell.outer}), cell);
  // Slices along x and y never cross the notch here, so every edge, inner ones included, is found.
  EXPECT_LE(coverage_ratio(boundary, T, edges_of(ell.outer), 0.02, 1.5 * cell), 1.0);
}

TEST(PaperBoundary, HoleSmallerThanSlicingIsIgnored) {
  const double cell = 0.005;
  const Region plate{rect(-0.3, -0.2, 0.3, 0.2), {circle({0.05, 0.02}, 0.0075)}};  // 15 mm < alpha_s
  const Isometry3d T = tilted_pose();
  const Points cloud = make_cloud(plate, cell, T);
  ASSERT_LT(cloud.size(), 121u * 81u);  // the hole removed grid points
  const Points boundary = estimate_boundary(cloud, BoundaryParams{});
  EXPECT_LE(max_distance_to_outlines(boundary, T, {plate.outer}), cell);
  EXPECT_LE(coverage_ratio(boundary, T, edges_of(plate.outer), 0.02, 1.5 * cell), 1.0);
}

// Documented behaviour of the paper's method: only the two extreme points of each slice are kept, so
// the edges of an interior hole, however large, are not found (every slice spans the whole plate).
TEST(PaperBoundary, LargeHoleEdgesAreNotFound) {
  const double cell = 0.005;
  const Polygon hole = rect(-0.15, -0.1, 0.15, 0.1);  // 0.3 x 0.2 m, 15 x alpha_s
  const Region plate{rect(-0.3, -0.2, 0.3, 0.2), {hole}};
  const Isometry3d T = tilted_pose();
  const Points boundary = estimate_boundary(make_cloud(plate, cell, T), BoundaryParams{});
  EXPECT_LE(max_distance_to_outlines(boundary, T, {plate.outer}), cell);
  double nearest_to_hole = 1e9;
  for (const Vector3f& p : boundary)
    nearest_to_hole = std::min(nearest_to_hole, outline_distance(to_plate(T, p), hole));
  std::printf("large hole: nearest boundary point to the hole outline %.3f m\n", nearest_to_hole);
  EXPECT_GT(nearest_to_hole, 0.05);
  EXPECT_LE(coverage_ratio(boundary, T, edges_of(plate.outer), 0.02, 1.5 * cell), 1.0);
}

TEST(PaperBoundary, FarthestPair2dIsExact) {
  auto brute = [](const std::vector<Vector2d>& p) {
    double best = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j) best = std::max(best, (p[i] - p[j]).norm());
    }
    return best;
  };
  auto check = [&](const std::vector<Vector2d>& p) {
    const auto [i, j] = detail::farthest_pair_2d(p);
    ASSERT_GE(i, 0);
    ASSERT_GE(j, 0);
    EXPECT_NEAR((p[i] - p[j]).norm(), brute(p), 1e-12);
  };
  EXPECT_EQ(detail::farthest_pair_2d({}), std::make_pair(-1, -1));
  EXPECT_EQ(detail::farthest_pair_2d({Vector2d(1, 2)}), std::make_pair(0, 0));
  for (const unsigned seed : {31u, 32u, 33u, 34u, 35u, 36u, 37u, 38u, 39u, 40u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (const int count : {2, 3, 4, 5, 10, 50, 400}) {
      std::vector<Vector2d> p;
      for (int k = 0; k < count; ++k) p.emplace_back(u(rng), 0.3 * u(rng));
      check(p);
      // Points on an ellipse: every point is a hull vertex (exercises the calipers).
      std::vector<Vector2d> e;
      for (int k = 0; k < count; ++k) {
        const double a = 2.0 * std::numbers::pi * u(rng);
        e.emplace_back(std::cos(a), 0.6 * std::sin(a));
      }
      check(e);
    }
    // Grids (collinear points, ties), duplicates, all collinear, all identical.
    std::vector<Vector2d> grid;
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 4; ++j) grid.emplace_back(0.01 * i, 0.01 * j);
    }
    grid.push_back(grid[5]);
    check(grid);
    std::vector<Vector2d> line;
    for (int k = 0; k < 20; ++k) line.emplace_back(u(rng), 0.5);
    check(line);
    check(std::vector<Vector2d>(5, Vector2d(0.2, 0.3)));
  }
}

TEST(PaperBoundary, BadInput) {
  const BoundaryParams params;
  EXPECT_TRUE(estimate_boundary({}, params).empty());
  EXPECT_TRUE(estimate_boundary({{0, 0, 0}, {1, 0, 0}}, params).empty());  // fewer than 3 points
  EXPECT_TRUE(estimate_boundary(Points(10, Vector3f(kNaN, 0, 0)), params).empty());
  // NaN and inf points are skipped: same boundary as without them.
  const Region plate{rect(-0.3, -0.2, 0.3, 0.2), {}};
  const Points clean = make_cloud(plate, 0.01, tilted_pose());
  Points dirty;
  for (std::size_t k = 0; k < clean.size(); ++k) {
    if (k % 7 == 0) dirty.push_back({kNaN, kNaN, kNaN});
    if (k % 11 == 0) dirty.push_back({std::numeric_limits<float>::infinity(), 0, 0});
    if (k % 13 == 0) dirty.push_back({0, kNaN, 0});
    dirty.push_back(clean[k]);
  }
  EXPECT_EQ(estimate_boundary(dirty, params), estimate_boundary(clean, params));
  // Degenerate but finite: identical points, collinear points, huge coordinates.
  EXPECT_EQ(estimate_boundary(Points(5, Vector3f(1, 2, 3)), params),
            Points{Vector3f(1, 2, 3)});  // distance 0: one point
  Points line;
  for (int k = 0; k < 50; ++k) line.push_back({0.01f * k, 0.02f * k, 0.5f});
  const Points ends = estimate_boundary(line, params);
  EXPECT_NE(std::find(ends.begin(), ends.end(), line.front()), ends.end());
  EXPECT_NE(std::find(ends.begin(), ends.end(), line.back()), ends.end());
  const float big = std::numeric_limits<float>::max();
  for (const float h : {1e30f, big}) {
    const Points huge{{-h, 0, 0}, {h, 1, 0}, {0, h, 2}, {3, 4, 5}, {-h, -h, h}};
    EXPECT_FALSE(estimate_boundary(huge, params).empty());
    EXPECT_FALSE(estimate_boundary(huge, BoundaryParams{std::numeric_limits<double>::denorm_min()}).empty());
  }
  // Invalid parameters throw, naming the field and the value.
  for (const double bad : {0.0, -0.02, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      estimate_boundary(clean, BoundaryParams{bad});
      ADD_FAILURE() << "no throw for slicing " << bad;
    } catch (const core::ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("BoundaryParams.slicing must be finite and > 0, got"), std::string::npos)
          << e.what();
    }
  }
  try {
    BoundaryParams{-0.5}.validate();
  } catch (const core::ParameterError& e) {
    EXPECT_STREQ(e.what(), "BoundaryParams.slicing must be finite and > 0, got -0.5");
  }
}

// ---- Algorithm 2 ----

struct Scene {
  Points cloud;
  Points boundary;
  Vector3d centroid = Vector3d::Zero();
  Vector3d normal = Vector3d::UnitZ();
};

Scene make_scene(const Region& region, double spacing, const Isometry3d& T, std::mt19937* rng = nullptr,
                 double noise = 0.0) {
  Scene s;
  s.cloud = make_cloud(region, spacing, T, rng, 0.0, noise);
  s.boundary = estimate_boundary(s.cloud, BoundaryParams{});
  for (const Vector3f& p : s.cloud) s.centroid += p.cast<double>();
  s.centroid /= static_cast<double>(s.cloud.size());
  s.normal = T.linear().col(2);
  return s;
}

void expect_rectangle_geometry(const AreaRectangle& r, const AreaCheckParams& params) {
  const auto& p = r.points;
  // Corners in cyclic order: R1-R2 is the width edge through the anchor, R2-R3 a length edge.
  EXPECT_NEAR((p[0] - p[1]).norm(), params.width, 1e-12);
  EXPECT_NEAR((p[1] - p[2]).norm(), params.length, 1e-12);
  EXPECT_NEAR((p[2] - p[3]).norm(), params.width, 1e-12);
  EXPECT_NEAR((p[3] - p[0]).norm(), params.length, 1e-12);
  EXPECT_NEAR((p[0] - p[2]).norm(), std::hypot(params.width, params.length), 1e-12);
  EXPECT_NEAR((p[1] - p[0]).dot(p[2] - p[1]), 0.0, 1e-12);
  for (int k = 0; k < 4; ++k) EXPECT_LT((p[4 + k] - 0.5 * (p[k] + p[(k + 1) % 4])).norm(), 1e-12);
}

void expect_pose_frame(const AreaCheckResult& result, const Vector3d& normal) {
  const Eigen::Matrix3d R = result.pose.linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((R.col(2) - normal.normalized()).norm(), 1e-12);
  EXPECT_LT((R.col(0).cross(R.col(1)) - R.col(2)).norm(), 1e-12);
}

TEST(PaperArea, LargePlateIsAvailable) {
  const Region plate{rect(-0.5, -0.4, 0.5, 0.4), {}};
  const Isometry3d T = tilted_pose();
  const Scene s = make_scene(plate, 0.01, T);
  const AreaCheckParams params;
  const AreaCheckResult result = check_area(s.boundary, s.centroid, s.normal, params);
  ASSERT_TRUE(result.area_available) << result.reason;
  ASSERT_GE(result.selected, 0);
  ASSERT_EQ(result.selected + 1, static_cast<int>(result.rectangles.size()));  // stops at the first accepted
  EXPECT_EQ(result.selected, 0);  // the nearest boundary point (mid long edge) already fits
  const AreaRectangle& r = result.rectangles[result.selected];
  EXPECT_TRUE(r.accepted);
  for (const bool in : r.inside) EXPECT_TRUE(in);
  expect_rectangle_geometry(r, params);
  // The width edge runs through the boundary point N_i, so R1, R2 lie on the outline: allow 5 mm
  // (the edge is tilted by the angle between e_x and the outline's normal). The far corners are inside.
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(on_steel(to_plate(T, r.points[k].cast<float>()), plate, 0.005)) << "corner " << k;
  }
  for (int k = 2; k < 4; ++k) EXPECT_TRUE(on_steel(to_plate(T, r.points[k].cast<float>()), plate));
  expect_pose_frame(result, s.normal);
  const Vector3d centre = 0.25 * (r.points[0] + r.points[1] + r.points[2] + r.points[3]);
  EXPECT_LT((result.pose.translation() - centre).norm(), 1e-12);
  EXPECT_LT((result.paper_position - (centre - Vector3d(0, params.length / 4, 0))).norm(), 1e-12);
  // x points from the centroid towards the anchor, in the plane.
  EXPECT_GT(result.pose.linear().col(0).dot(r.anchor - s.centroid), 0.0);
  EXPECT_TRUE(result.reason.empty());
}

TEST(PaperArea, PoseFrameOverRandomPlates) {
  const Region plate{rect(-0.5, -0.4, 0.5, 0.4), {}};
  for (const unsigned seed : {41u, 42u, 43u, 44u, 45u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const Isometry3d T = random_pose(rng);
    const Scene s = make_scene(plate, 0.01, T, &rng, 0.001);
    const AreaCheckResult result = check_area(s.boundary, s.centroid, s.normal, AreaCheckParams{});
    ASSERT_TRUE(result.area_available) << result.reason;
    expect_pose_frame(result, s.normal);
    for (const AreaRectangle& r : result.rectangles) expect_rectangle_geometry(r, AreaCheckParams{});
    // The footprint centre lies on the plate, 0.14 m in from the outline.
    EXPECT_TRUE(on_steel(to_plate(T, result.pose.translation().cast<float>()), plate));
  }
}

TEST(PaperArea, PlateSmallerThanFootIsNotAvailable) {
  const Region plate{rect(-0.1, -0.1, 0.1, 0.1), {}};
  const Scene s = make_scene(plate, 0.005, tilted_pose());
  const AreaCheckParams params;
  const AreaCheckResult result = check_area(s.boundary, s.centroid, s.normal, params);
  EXPECT_FALSE(result.area_available);
  EXPECT_EQ(result.selected, -1);
  EXPECT_EQ(static_cast<int>(result.rectangles.size()), params.n);
  for (const AreaRectangle& r : result.rectangles) {
    EXPECT_FALSE(r.accepted);
    expect_rectangle_geometry(r, params);
  }
  EXPECT_NE(result.reason.find("no rectangle fits"), std::string::npos) << result.reason;
}

TEST(PaperArea, StripNarrowerThanFootIsNotAvailable) {
  const Region strip{rect(-0.075, -0.5, 0.075, 0.5), {}};  // 0.15 m wide < w = 0.24 m
  const Scene s = make_scene(strip, 0.005, tilted_pose());
  const AreaCheckResult result = check_area(s.boundary, s.centroid, s.normal, AreaCheckParams{});
  EXPECT_FALSE(result.area_available);
  EXPECT_FALSE(result.reason.empty());
}

// Fails by design (1): the L's centroid lies off the steel, in the notch. The candidates N_i are the
// inner-corner boundary points and each rectangle extends from them towards the centroid, i.e. into
// the notch, so every rectangle is rejected although a foot fits easily in either 0.3 m arm.
TEST(PaperArea, PaperFailsOnLShapeWithCentroidOffSteel) {
  const Region ell{l_shape(1.0, 1.0, 0.3), {}};
  const Isometry3d T = tilted_pose();
  const Scene s = make_scene(ell, 0.01, T);
  const Vector2d c = (T.inverse() * s.centroid).head<2>();
  ASSERT_FALSE(on_steel(c, ell)) << "centroid " << c.transpose();
  for (const Vector2d& corner : rect(0.5, 0.03, 0.78, 0.27)) ASSERT_TRUE(on_steel(corner, ell));  // a foot fits
  const AreaCheckResult result = check_area(s.boundary, s.centroid, s.normal, AreaCheckParams{});
  EXPECT_FALSE(result.area_available);
  EXPECT_EQ(result.rectangles.size(), 5u);
  for (const AreaRectangle& r : result.rectangles) {
    EXPECT_LT(outline_distance(to_plate(T, r.anchor.cast<float>()), {{1.0, 0.3}, {0.3, 0.3}, {0.3, 1.0}}), 0.011);
  }
  std::printf("L-shape: %s\n", result.reason.c_str());
}

// Fails by design (2): Algorithm 1 does not find the edges of a large interior hole, so Algorithm 2
// accepts a rectangle at the outer edge that hangs over the hole: area_available is true, the pose is
// not on steel everywhere.
TEST(PaperArea, PaperAcceptsFootprintOverLargeHole) {
  const Region frame{rect(-0.5, -0.4, 0.5, 0.4), {rect(-0.25, -0.2, 0.25, 0.2)}};
  const Isometry3d T = tilted_pose();
  const Scene s = make_scene(frame, 0.01, T);
  const AreaCheckResult result = check_area(s.boundary, s.centroid, s.normal, AreaCheckParams{});
  ASSERT_TRUE(result.area_available) << result.reason;
  const AreaRectangle& r = result.rectangles[result.selected];
  int off_steel = 0;
  for (const Vector3d& p : r.points) off_steel += on_steel(to_plate(T, p.cast<float>()), frame) ? 0 : 1;
  std::printf("large hole: selected rectangle has %d of 8 points over the hole\n", off_steel);
  EXPECT_GE(off_steel, 2);  // at least the two far corners
}

TEST(PaperArea, BadInput) {
  const Region plate{rect(-0.5, -0.4, 0.5, 0.4), {}};
  const Scene s = make_scene(plate, 0.01, tilted_pose());
  const AreaCheckParams params;
  const AreaCheckResult good = check_area(s.boundary, s.centroid, s.normal, params);
  ASSERT_TRUE(good.area_available);

  const AreaCheckResult empty = check_area({}, s.centroid, s.normal, params);
  EXPECT_FALSE(empty.area_available);
  EXPECT_NE(empty.reason.find("boundary has 0 finite points"), std::string::npos) << empty.reason;

  const Points few(s.boundary.begin(), s.boundary.begin() + 4);  // fewer than n = 5
  const AreaCheckResult too_few = check_area(few, s.centroid, s.normal, params);
  EXPECT_FALSE(too_few.area_available);
  EXPECT_NE(too_few.reason.find("fewer than max(n, m, 3) = 5"), std::string::npos) << too_few.reason;

  // NaN boundary points are skipped: same answer as without them.
  Points dirty;
  for (const Vector3f& p : s.boundary) {
    dirty.push_back(p);
    dirty.push_back({kNaN, 0, 0});
  }
  const AreaCheckResult with_nan = check_area(dirty, s.centroid, s.normal, params);
  ASSERT_TRUE(with_nan.area_available);
  EXPECT_TRUE(with_nan.pose.isApprox(good.pose, 1e-12));
  EXPECT_FALSE(check_area(Points(20, Vector3f(kNaN, kNaN, kNaN)), s.centroid, s.normal, params).area_available);

  // A non-unit normal is normalised: same answer.
  const AreaCheckResult scaled = check_area(s.boundary, s.centroid, 7.5 * s.normal, params);
  ASSERT_TRUE(scaled.area_available);
  EXPECT_TRUE(scaled.pose.isApprox(good.pose, 1e-12));
  // A flipped normal flips e_z (and e_y); the frame stays right-handed.
  const AreaCheckResult flipped = check_area(s.boundary, s.centroid, -s.normal, params);
  ASSERT_TRUE(flipped.area_available);
  expect_pose_frame(flipped, -s.normal);

  const AreaCheckResult huge_normal = check_area(s.boundary, s.centroid, 1e200 * s.normal, params);
  ASSERT_TRUE(huge_normal.area_available);
  EXPECT_TRUE(huge_normal.pose.isApprox(good.pose, 1e-12));

  // Zero or non-finite normal, non-finite centroid: not available, with a reason (no throw).
  for (const Vector3d& bad : {Vector3d(0, 0, 0), Vector3d(std::nan(""), 0, 1), Vector3d(0, 0, HUGE_VAL)}) {
    const AreaCheckResult r = check_area(s.boundary, s.centroid, bad, params);
    EXPECT_FALSE(r.area_available);
    EXPECT_NE(r.reason.find("normal"), std::string::npos) << r.reason;
  }
  const AreaCheckResult bad_c = check_area(s.boundary, Vector3d(std::nan(""), 0, 0), s.normal, params);
  EXPECT_FALSE(bad_c.area_available);
  EXPECT_NE(bad_c.reason.find("centroid"), std::string::npos);

  // Invalid params throw, naming the field and the value.
  auto expect_throw = [&](AreaCheckParams p, const std::string& message) {
    try {
      check_area(s.boundary, s.centroid, s.normal, p);
      ADD_FAILURE() << "no throw for " << message;
    } catch (const core::ParameterError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  AreaCheckParams p;
  p.n = 0;
  expect_throw(p, "AreaCheckParams.n must be >= 1, got 0");
  p = {};
  p.m = -2;
  expect_throw(p, "AreaCheckParams.m must be >= 1, got -2");
  p = {};
  p.t = -0.1;
  expect_throw(p, "AreaCheckParams.t must be finite and in [0, 1), got -0.1");
  p.t = 1.0;
  expect_throw(p, "AreaCheckParams.t must be finite and in [0, 1), got 1");
  p.t = std::nan("");
  expect_throw(p, "AreaCheckParams.t must be finite and in [0, 1), got nan");
  p = {};
  p.length = 0.0;
  expect_throw(p, "AreaCheckParams.length must be finite and > 0, got 0");
  p = {};
  p.width = -0.24;
  expect_throw(p, "AreaCheckParams.width must be finite and > 0, got -0.24");
  p.width = std::numeric_limits<double>::infinity();
  expect_throw(p, "AreaCheckParams.width must be finite and > 0, got inf");
}

// ---- Speed ----

// Tilted plate, and a plate facing the camera (one wide slice along z: the convex-hull path).
class PaperAreaSpeed : public testing::TestWithParam<bool> {};

TEST_P(PaperAreaSpeed, BothAlgorithmsOnEightThousandPoints) {
  const unsigned seed = 51;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  const Region plate{rect(-0.25, -0.2, 0.25, 0.2), {}};  // 5 mm grid: 101 x 81 = 8181 points
  Isometry3d T = tilted_pose();
  if (!GetParam()) T.linear().setIdentity();
  const Points cloud = make_cloud(plate, 0.005, T, &rng, 0.0, 0.001);
  ASSERT_EQ(cloud.size(), 8181u);
  Vector3d centroid = Vector3d::Zero();
  for (const Vector3f& p : cloud) centroid += p.cast<double>();
  centroid /= static_cast<double>(cloud.size());
  const Vector3d normal = T.linear().col(2);

  using Clock = std::chrono::steady_clock;
  std::vector<double> t_boundary;
  std::vector<double> t_area;
  bool available = false;
  for (int run = 0; run < 31; ++run) {
    const auto t0 = Clock::now();
    const Points boundary = estimate_boundary(cloud, BoundaryParams{});
    const auto t1 = Clock::now();
    const AreaCheckResult result = check_area(boundary, centroid, normal, AreaCheckParams{});
    const auto t2 = Clock::now();
    available = result.area_available;
    t_boundary.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    t_area.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double mb = median(t_boundary);
  const double ma = median(t_area);
  std::printf("8181 points, %s plate: Algorithm 1 %.3f ms, Algorithm 2 %.3f ms, total %.3f ms (medians of 31)\n",
              GetParam() ? "tilted" : "facing", mb, ma, mb + ma);
  EXPECT_TRUE(available);  // the time is printed, not asserted: a test must not fail on a busy machine
}

INSTANTIATE_TEST_SUITE_P(Plates, PaperAreaSpeed, testing::Values(true, false),
                         [](const testing::TestParamInfo<bool>& info) { return info.param ? "tilted" : "facing"; });

}  // namespace
}  // namespace ara::perception
