#include "ara/perception/paper_area.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "ara/core/error.hpp"

namespace ara::perception {
namespace {

template <class T>
[[noreturn]] void throw_field(const char* field, const char* rule, T value) {
  std::ostringstream msg;
  msg << field << " must be " << rule << ", got " << value;
  throw core::ParameterError(msg.str());
}

// A point in the cloud's best-fit plane coordinates. The cloud's are float (like its points, and half
// the memory, which keeps the per-frame buffers small) unless they would overflow a float; arithmetic
// is in double.
template <class T>
struct P2 {
  T a;
  T b;
};

// Twice the signed area of (o, p, q): > 0 when q is left of o -> p.
template <class T>
double cross(const P2<T>& o, const P2<T>& p, const P2<T>& q) {
  return (double(p.a) - o.a) * (double(q.b) - o.b) - (double(p.b) - o.b) * (double(q.a) - o.a);
}

template <class T>
double dist2(const P2<T>& p, const P2<T>& q) {
  const double da = double(p.a) - q.a;
  const double db = double(p.b) - q.b;
  return da * da + db * db;
}

template <class T>
bool lex_less(const P2<T>& p, const P2<T>& q) {
  return p.a < q.a || (p.a == q.a && p.b < q.b);
}

// Convex hull (Andrew's monotone chain) of idx[0..k), which must be sorted by lex_less on c. Writes
// the hull's vertices counter-clockwise, without collinear ones, into hull; returns their count.
template <class T>
int convex_hull(const int* idx, int k, const std::vector<P2<T>>& c, std::vector<int>& hull) {
  hull.resize(2 * static_cast<std::size_t>(k) + 1);
  if (k <= 2) {
    std::copy(idx, idx + k, hull.begin());
    return k;
  }
  int h = 0;
  for (int i = 0; i < k; ++i) {
    while (h >= 2 && cross(c[hull[h - 2]], c[hull[h - 1]], c[idx[i]]) <= 0.0) --h;
    hull[h++] = idx[i];
  }
  for (int i = k - 2, lower = h + 1; i >= 0; --i) {
    while (h >= lower && cross(c[hull[h - 2]], c[hull[h - 1]], c[idx[i]]) <= 0.0) --h;
    hull[h++] = idx[i];
  }
  return h - 1;  // the last point repeats the first
}

// Farthest pair among the hull's vertices: rotating calipers over antipodal pairs, exact.
template <class T>
std::pair<int, int> hull_diameter(const std::vector<int>& hull, int h, const std::vector<P2<T>>& c) {
  if (h == 1) return {hull[0], hull[0]};
  std::pair<int, int> best{hull[0], hull[1]};
  double best_d2 = dist2(c[hull[0]], c[hull[1]]);
  if (h == 2) return best_d2 > 0.0 ? best : std::pair<int, int>{hull[0], hull[0]};  // coincident: one point
  int j = 1;
  for (int i = 0; i < h; ++i) {
    const int ni = (i + 1) % h;
    // Advance j while the area of (i, ni, j) grows: j is then antipodal to edge (i, ni).
    for (int steps = 0; steps < h; ++steps) {
      const int nj = (j + 1) % h;
      if (cross(c[hull[i]], c[hull[ni]], c[hull[nj]]) > cross(c[hull[i]], c[hull[ni]], c[hull[j]])) {
        j = nj;
      } else {
        break;
      }
    }
    for (const int p : {i, ni}) {
      const double d2 = dist2(c[hull[p]], c[hull[j]]);
      if (d2 > best_d2) {
        best_d2 = d2;
        best = {hull[p], hull[j]};
      }
    }
  }
  return best;
}

// Scratch buffers reused across slices, so slicing allocates only while they grow.
struct Scratch {
  std::vector<double> s;
  std::vector<int> left;
  std::vector<int> right;
  std::vector<int> candidates;
  std::vector<int> hull;
};

template <class T>
std::pair<int, int> brute_force_pair(const int* idx, int k, const std::vector<P2<T>>& c) {
  std::pair<int, int> best{idx[0], idx[0]};
  double best_d2 = 0.0;
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      const double d2 = dist2(c[idx[i]], c[idx[j]]);
      if (d2 > best_d2) {
        best_d2 = d2;
        best = {idx[i], idx[j]};
      }
    }
  }
  return best;
}

// Exact farthest pair of idx[0..k) through the convex hull. Points strictly inside the polygon of the
// extremes in 8 directions cannot be hull vertices and are dropped first (Akl-Toussaint), so that
// only the few points near the outline are sorted.
template <class T>
std::pair<int, int> hull_pair(const int* idx, int k, const std::vector<P2<T>>& c, Scratch& scratch) {
  if (k <= 3) return brute_force_pair(idx, k, c);
  // Extremes along a, a+b, b, b-a, -a, -(a+b), -b, a-b: counter-clockwise around the hull.
  std::array<int, 8> ext;
  ext.fill(idx[0]);
  std::array<double, 8> val;
  auto keys = [](const P2<T>& q) {
    const double a = q.a;
    const double b = q.b;
    return std::array<double, 8>{a, a + b, b, b - a, -a, -a - b, -b, a - b};
  };
  val = keys(c[idx[0]]);
  for (int i = 1; i < k; ++i) {
    const std::array<double, 8> v = keys(c[idx[i]]);
    for (int d = 0; d < 8; ++d) {
      if (v[d] > val[d]) {
        val[d] = v[d];
        ext[d] = idx[i];
      }
    }
  }
  std::array<int, 8> poly;
  int corners = 0;
  for (int d = 0; d < 8; ++d) {
    if (corners == 0 || ext[d] != poly[corners - 1]) poly[corners++] = ext[d];
  }
  while (corners > 1 && poly[corners - 1] == poly[0]) --corners;
  const double extent = std::max(val[0] + val[4], val[2] + val[6]);  // bounding box size
  const double margin = 1e-12 * extent * extent;                     // keep points on the polygon's edges
  scratch.candidates.clear();
  for (int i = 0; i < k; ++i) {
    bool inside = corners >= 3;
    for (int e = 0; e < corners && inside; ++e) {
      inside = cross(c[poly[e]], c[poly[(e + 1) % corners]], c[idx[i]]) > margin;
    }
    if (!inside) scratch.candidates.push_back(idx[i]);
  }
  std::sort(scratch.candidates.begin(), scratch.candidates.end(), [&](int p, int q) { return lex_less(c[p], c[q]); });
  const int h = convex_hull(scratch.candidates.data(), static_cast<int>(scratch.candidates.size()), c, scratch.hull);
  return hull_diameter(scratch.hull, h, c);
}

// Algorithm 1, line 11: exact farthest pair of one slice idx[0..k). A slice of a plane is a strip
// along `dir` (unit, in plane coordinates). With s the coordinate along dir and W the strip's width
// across it, |pq|^2 <= (s_q - s_p)^2 + W^2, so only pairs with |s_q - s_p| > g = sqrt(L^2 - W^2) can
// beat the pair at the two ends of the strip (distance L): points within about W^2 / 2L of the ends.
// Those are compared by brute force; wide slices go through the convex hull instead.
template <class T>
std::pair<int, int> slice_farthest_pair(const int* idx, int k, const std::vector<P2<T>>& c, const P2<double>& dir,
                                        Scratch& scratch) {
  if (k <= 3) return brute_force_pair(idx, k, c);
  if (dir.a != 0.0 || dir.b != 0.0) {
    scratch.s.resize(static_cast<std::size_t>(k));
    int lo = 0;
    int hi = 0;
    double t_min = std::numeric_limits<double>::infinity();
    double t_max = -t_min;
    for (int i = 0; i < k; ++i) {
      const double a = c[idx[i]].a;
      const double b = c[idx[i]].b;
      scratch.s[i] = a * dir.a + b * dir.b;
      const double t = b * dir.a - a * dir.b;
      t_min = std::min(t_min, t);
      t_max = std::max(t_max, t);
      if (scratch.s[i] < scratch.s[lo]) lo = i;
      if (scratch.s[i] > scratch.s[hi]) hi = i;
    }
    const double l2 = dist2(c[idx[lo]], c[idx[hi]]);
    const double w2 = (t_max - t_min) * (t_max - t_min);
    if (l2 > 4.0 * w2) {
      // Slightly loose threshold, so that rounding in s never drops a candidate.
      const double g = std::sqrt(l2 - w2) - 1e-9 * std::sqrt(l2);
      scratch.left.clear();
      scratch.right.clear();
      for (int i = 0; i < k; ++i) {
        if (scratch.s[i] <= scratch.s[hi] - g) scratch.left.push_back(idx[i]);
        if (scratch.s[i] >= scratch.s[lo] + g) scratch.right.push_back(idx[i]);
      }
      const std::size_t pairs = scratch.left.size() * scratch.right.size();
      if (pairs <= 4 * static_cast<std::size_t>(k) + 64) {
        std::pair<int, int> best{idx[lo], idx[hi]};
        double best_d2 = l2;
        for (const int p : scratch.left) {
          for (const int q : scratch.right) {
            const double d2 = dist2(c[p], c[q]);
            if (d2 > best_d2) {
              best_d2 = d2;
              best = {p, q};
            }
          }
        }
        return best_d2 > 0.0 ? best : std::pair<int, int>{best.first, best.first};
      }
    }
  }
  return hull_pair(idx, k, c, scratch);
}

// Algorithm 1, lines 6-15, on the finite points `valid` with plane coordinates of type T: marks the
// two farthest points of every slice in is_boundary (indexed like valid).
template <class T>
void slice_and_mark(const Points& plane_points, const std::vector<int>& valid, const Eigen::Vector3d& mean,
                    const Eigen::Matrix3d& axes, double alpha, std::vector<unsigned char>& is_boundary) {
  const int count = static_cast<int>(valid.size());
  const Eigen::Vector3d u = axes.col(2);  // eigenvalues ascending: the two largest span the plane
  const Eigen::Vector3d v = axes.col(1);
  std::vector<P2<T>> coords(valid.size());
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d d = plane_points[valid[k]].cast<double>() - mean;
    coords[k] = {static_cast<T>(d.dot(u)), static_cast<T>(d.dot(v))};
  }

  std::vector<int> bucketed(valid.size());
  std::vector<int> starts;
  std::vector<int> fill;
  std::vector<double> keys;
  Scratch scratch;
  P2<double> dir{0.0, 0.0};
  auto process = [&](const int* idx, int k) {
    const auto [pa, pb] = slice_farthest_pair(idx, k, coords, dir, scratch);  // line 11
    is_boundary[pa] = 1;                                                      // line 12: B_s = B_s U {A, B}
    is_boundary[pb] = 1;
  };

  // Line 6: the planes yz, zx, xy, i.e. slicing along x, y and z.
  for (int axis = 0; axis < 3; ++axis) {
    double d_min = plane_points[valid[0]][axis];  // lines 3-4
    double d_max = d_min;
    for (const int i : valid) {
      d_min = std::min(d_min, static_cast<double>(plane_points[i][axis]));
      d_max = std::max(d_max, static_cast<double>(plane_points[i][axis]));
    }
    // Lines 7-10: slice i is centred at sl_i = d_min + i alpha_s and holds [sl_i - alpha_s/2,
    // sl_i + alpha_s/2). We start at i = 0, not 1: otherwise the points in the first half slice
    // [d_min, d_min + alpha_s/2), the extremes along this axis, are in no slice. The last slice is
    // the one holding d_max, as in the paper's loop.
    const double last_slice = std::floor((d_max - d_min) / alpha + 0.5);
    // A slice meets the plane along (normal x axis): the slice's direction in plane coordinates.
    const Eigen::Vector3d along = axes.col(0).cross(Eigen::Vector3d::Unit(axis));
    const double along_norm = along.norm();
    dir = along_norm > 1e-3 ? P2<double>{along.dot(u) / along_norm, along.dot(v) / along_norm} : P2<double>{0.0, 0.0};
    if (last_slice <= 4.0 * count + 64.0) {
      // Counting sort into slices.
      const int slices = static_cast<int>(last_slice) + 1;
      auto slice_of = [&](int k) {
        const double c = plane_points[valid[k]][axis];
        // floor by truncation: the value is >= 0.5 and, with last_slice bounded, fits an int.
        return std::min(slices - 1, static_cast<int>((c - d_min) / alpha + 0.5));
      };
      starts.assign(static_cast<std::size_t>(slices) + 1, 0);
      for (int k = 0; k < count; ++k) ++starts[slice_of(k) + 1];
      std::partial_sum(starts.begin(), starts.end(), starts.begin());
      fill.assign(starts.begin(), starts.end() - 1);
      for (int k = 0; k < count; ++k) bucketed[fill[slice_of(k)]++] = k;
      for (int s = 0; s < slices; ++s) {
        const int k = starts[s + 1] - starts[s];
        if (k > 0) process(bucketed.data() + starts[s], k);
      }
    } else {
      // Sparse clouds (few points over a long range): group by slice key instead of one bucket
      // per slice, so memory does not grow with the range.
      keys.resize(valid.size());
      for (int k = 0; k < count; ++k) keys[k] = std::floor((plane_points[valid[k]][axis] - d_min) / alpha + 0.5);
      std::iota(bucketed.begin(), bucketed.end(), 0);
      std::stable_sort(bucketed.begin(), bucketed.end(), [&](int p, int q) { return keys[p] < keys[q]; });
      for (int begin = 0; begin < count;) {
        int end = begin + 1;
        while (end < count && keys[bucketed[end]] == keys[bucketed[begin]]) ++end;
        process(bucketed.data() + begin, end - begin);
        begin = end;
      }
    }
  }
}

}  // namespace

void BoundaryParams::validate() const {
  if (!std::isfinite(slicing) || slicing <= 0.0) throw_field("BoundaryParams.slicing", "finite and > 0", slicing);
}

void AreaCheckParams::validate() const {
  if (n < 1) throw_field("AreaCheckParams.n", ">= 1", n);
  if (m < 1) throw_field("AreaCheckParams.m", ">= 1", m);
  if (!std::isfinite(t) || t < 0.0 || t >= 1.0) throw_field("AreaCheckParams.t", "finite and in [0, 1)", t);
  if (!std::isfinite(length) || length <= 0.0) throw_field("AreaCheckParams.length", "finite and > 0", length);
  if (!std::isfinite(width) || width <= 0.0) throw_field("AreaCheckParams.width", "finite and > 0", width);
}

namespace detail {

std::pair<int, int> farthest_pair_2d(const std::vector<Eigen::Vector2d>& points) {
  const int k = static_cast<int>(points.size());
  if (k == 0) return {-1, -1};
  std::vector<P2<double>> c(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) c[i] = {points[i].x(), points[i].y()};
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  Scratch scratch;
  return hull_pair(order.data(), k, c, scratch);
}

}  // namespace detail

Points estimate_boundary(const Points& plane_points, const BoundaryParams& params) {
  params.validate();

  // NaN / inf points (invalid depth pixels) are skipped.
  std::vector<int> valid;
  valid.reserve(plane_points.size());
  double max_abs = 0.0;
  for (std::size_t i = 0; i < plane_points.size(); ++i) {
    if (plane_points[i].allFinite()) {
      valid.push_back(static_cast<int>(i));
      max_abs = std::max(max_abs, static_cast<double>(plane_points[i].cwiseAbs().maxCoeff()));
    }
  }
  const int count = static_cast<int>(valid.size());
  if (count < 3) return {};  // no area to bound

  // Best-fit plane (PCA). Farthest pairs are measured in it: exact for a planar cloud, and for
  // out-of-plane noise of height h the 3D distance differs only by O(h^2 / distance).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const int i : valid) mean += plane_points[i].cast<double>();
  mean /= count;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const int i : valid) {
    const Eigen::Vector3d d = plane_points[i].cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);

  std::vector<unsigned char> is_boundary(valid.size(), 0);
  if (max_abs < 1e30) {
    slice_and_mark<float>(plane_points, valid, mean, eig.eigenvectors(), params.slicing, is_boundary);
  } else {  // centred coordinates could overflow a float
    slice_and_mark<double>(plane_points, valid, mean, eig.eigenvectors(), params.slicing, is_boundary);
  }

  Points boundary;
  for (int k = 0; k < count; ++k) {
    if (is_boundary[k]) boundary.push_back(plane_points[valid[k]]);
  }
  return boundary;
}

AreaCheckResult check_area(const Points& boundary, const Eigen::Vector3d& centroid, const Eigen::Vector3d& normal,
                           const AreaCheckParams& params) {
  params.validate();
  AreaCheckResult result;
  if (!centroid.allFinite()) {
    result.reason = "centroid is not finite";
    return result;
  }
  const double normal_norm = normal.stableNorm();  // no overflow for huge components
  if (!normal.allFinite() || !(normal_norm > 1e-12)) {
    result.reason = "plane normal is zero or not finite";
    return result;
  }
  const Eigen::Vector3d e_z = normal / normal_norm;  // Algorithm 2, line 6 (normalised)

  std::vector<Eigen::Vector3d> pts;
  pts.reserve(boundary.size());
  for (const Eigen::Vector3f& p : boundary) {
    if (p.allFinite()) pts.push_back(p.cast<double>());
  }
  const std::size_t needed = static_cast<std::size_t>(std::max({params.n, params.m, 3}));
  if (pts.size() < needed) {
    result.reason = "boundary has " + std::to_string(pts.size()) +
                    " finite points, fewer than max(n, m, 3) = " + std::to_string(needed);
    return result;
  }

  std::vector<double> to_centroid(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) to_centroid[i] = (pts[i] - centroid).norm();

  // Line 2: N_clos, the n boundary points closest to the centroid, nearest first.
  std::vector<int> order(pts.size());
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + params.n, order.end(), [&](int p, int q) {
    return to_centroid[p] < to_centroid[q] || (to_centroid[p] == to_centroid[q] && p < q);
  });

  const double l = params.length;
  const double w = params.width;
  std::vector<double> neighbour_d2(pts.size());
  std::vector<int> idx(pts.size());
  int skipped = 0;
  for (int candidate = 0; candidate < params.n; ++candidate) {  // line 3
    const int anchor_index = order[candidate];
    // The rectangle lies in the fitted plane: N_i projected onto the plane through the centroid.
    const Eigen::Vector3d anchor = pts[anchor_index] - (pts[anchor_index] - centroid).dot(e_z) * e_z;
    // Line 5: e_x = N_i - C, taken in the plane (projected) so that the frame is orthogonal.
    Eigen::Vector3d e_x = anchor - centroid;
    e_x -= e_x.dot(e_z) * e_z;
    const double e_x_norm = e_x.norm();
    if (!(e_x_norm > 1e-9)) {  // N_i at the centroid: no direction towards it
      ++skipped;
      continue;
    }
    e_x /= e_x_norm;
    // Line 7 says e_y = e_x x e_z, which makes (e_x, e_y, e_z) left-handed; e_z x e_x is right-handed.
    const Eigen::Vector3d e_y = e_z.cross(e_x);

    AreaRectangle rect;
    rect.anchor = pts[anchor_index];
    // Lines 8-11 as written give width 2w (k_w has length w) and extend l away from the centroid,
    // off the plane beyond the boundary point. Read: width w centred on N_i, length l towards C.
    const Eigen::Vector3d half_w = 0.5 * w * e_y;
    const Eigen::Vector3d k_l = -l * e_x;
    rect.points[0] = anchor + half_w;       // R1
    rect.points[1] = anchor - half_w;       // R2
    rect.points[2] = rect.points[1] + k_l;  // R2 + k_l: corners kept in cyclic order
    rect.points[3] = rect.points[0] + k_l;  // R1 + k_l
    // Line 12: midpoints of consecutive corners (cyclic, R4 -> R1 closes the loop).
    for (int k = 0; k < 4; ++k) rect.points[4 + k] = 0.5 * (rect.points[k] + rect.points[(k + 1) % 4]);

    rect.accepted = true;          // line 14
    for (int k = 0; k < 8; ++k) {  // line 15
      const Eigen::Vector3d& r = rect.points[k];
      // Line 16: Q_i, the m boundary points closest to r_i.
      for (std::size_t j = 0; j < pts.size(); ++j) neighbour_d2[j] = (pts[j] - r).squaredNorm();
      std::iota(idx.begin(), idx.end(), 0);
      std::nth_element(idx.begin(), idx.begin() + (params.m - 1), idx.end(),
                       [&](int p, int q) { return neighbour_d2[p] < neighbour_d2[q]; });
      // Line 17: d_Q for m neighbours is read as their mean distance to the centroid.
      double d_q = 0.0;
      for (int j = 0; j < params.m; ++j) d_q += to_centroid[idx[j]];
      d_q /= params.m;
      const double d_r = (r - centroid).norm();
      // Line 18: inside when closer to C than its neighbours, or farther by less than t relative.
      const bool inside = d_r < d_q || (d_r > 0.0 && (d_r - d_q) / d_r < params.t);
      rect.inside[k] = inside;
      rect.accepted = rect.accepted && inside;  // line 19
    }
    result.rectangles.push_back(rect);

    if (rect.accepted) {  // lines 22-26
      result.area_available = true;
      result.selected = static_cast<int>(result.rectangles.size()) - 1;
      // Line 23: centroid of R; the 8 points of a rectangle share their centroid with its corners.
      const Eigen::Vector3d centre = 0.25 * (rect.points[0] + rect.points[1] + rect.points[2] + rect.points[3]);
      result.pose = Eigen::Isometry3d::Identity();
      result.pose.linear().col(0) = e_x;  // line 24, right-handed
      result.pose.linear().col(1) = e_y;
      result.pose.linear().col(2) = e_z;
      result.pose.translation() = centre;
      // Line 25 as written: y shifted by l/4 in the cloud's frame (reported only, not used in pose).
      result.paper_position = centre - Eigen::Vector3d(0.0, l / 4.0, 0.0);
      return result;
    }
  }

  std::ostringstream why;
  why << "no rectangle fits: " << result.rectangles.size() << " of the n = " << params.n
      << " boundary points closest to the centroid tried, none with all 8 points inside";
  if (skipped > 0) why << " (" << skipped << " skipped: anchor at the centroid)";
  result.reason = why.str();
  return result;
}

}  // namespace ara::perception
