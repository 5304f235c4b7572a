#include "ara/localization/edge_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::localization {

void EdgeMatchParams::validate() const {
  core::require_positive("edge_match.gate_m", gate_m);
  core::require_in_range("edge_match.max_angle_deg", max_angle_deg, 1, 90);
  core::require_positive("edge_match.huber_m", huber_m);
  core::require_positive("edge_match.point_sigma_m", point_sigma_m);
  core::require_in_range("edge_match.independent_points", independent_points, 1, 1e6);
  core::require_in_range("edge_match.iterations", iterations, 1, 1000);
  core::require_in_range("edge_match.min_points", min_points, 3, 1e6);
  core::require_positive("edge_match.heading_length_m", heading_length_m);
  core::require_positive("edge_match.min_sigma_m", min_sigma_m);
  core::require_ordered("edge_match.min_sigma_m", min_sigma_m, "edge_match.max_sigma_m", max_sigma_m);
  core::require_positive("edge_match.max_correction_m", max_correction_m);
  core::require_positive("edge_match.max_correction_rad", max_correction_rad);
  core::require_positive("edge_match.max_rms_m", max_rms_m);
}

const char* to_string(EdgeMatchStatus s) {
  switch (s) {
    case EdgeMatchStatus::ok: return "ok";
    case EdgeMatchStatus::too_few_points: return "too_few_points";
    case EdgeMatchStatus::unobservable: return "unobservable";
    case EdgeMatchStatus::too_far: return "too_far";
    case EdgeMatchStatus::inconsistent: return "inconsistent";
  }
  return "?";
}

std::vector<DrawnEdge> drawn_edges(const core::Region& face, const Eigen::Matrix3d& T) {
  if (const auto e = face.validity_error()) throw std::invalid_argument("drawn_edges: " + *e);
  std::vector<DrawnEdge> out;
  auto add = [&](const core::Polygon2& poly, bool hole) {
    // Off the steel is outside the outline and inside a hole: the right of a counter-clockwise
    // outline's edges, the left of a counter-clockwise hole's.
    const bool ccw = core::signed_area(poly) > 0;
    const double side = (ccw != hole) ? 1.0 : -1.0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d a = (T * poly[i].homogeneous()).head<2>(), b = (T * poly[(i + 1) % poly.size()].homogeneous()).head<2>();
      const Eigen::Vector2d d = (b - a).normalized();
      out.push_back({a, b, side * Eigen::Vector2d(d.y(), -d.x())});
    }
  };
  add(face.outline, false);
  for (const auto& h : face.holes) add(h, true);
  return out;
}

namespace {
struct Normal {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // sum w J^T J
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // sum w J r
  int paired = 0;
  double sum_sq = 0.0;
};

// Pairs every seen point with its drawn edge at pose x and sums the normal equations.
Normal accumulate(const std::vector<SeenEdge>& seen, const Eigen::Vector3d& x, const std::vector<DrawnEdge>& edges, const EdgeMatchParams& p) {
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  const double cos_max = std::cos(p.max_angle_deg * std::numbers::pi / 180.0);
  Normal n;
  for (const SeenEdge& e : seen) {
    const Eigen::Vector2d rp(c * e.p.x() - s * e.p.y(), s * e.p.x() + c * e.p.y());
    const Eigen::Vector2d q = rp + x.head<2>();
    const Eigen::Vector2d dir(c * e.outward.x() - s * e.outward.y(), s * e.outward.x() + c * e.outward.y());
    const DrawnEdge* best = nullptr;
    double best_r = 0.0;
    for (const DrawnEdge& d : edges) {
      if (dir.dot(d.outward) < cos_max) continue;
      const Eigen::Vector2d ab = d.b - d.a;
      const double len2 = ab.squaredNorm();
      if (len2 <= 0.0) continue;
      const double t = (q - d.a).dot(ab) / len2, slack = p.gate_m / std::sqrt(len2);
      if (t < -slack || t > 1.0 + slack) continue;
      const double r = d.outward.dot(q - d.a);
      if (std::abs(r) < p.gate_m && (!best || std::abs(r) < std::abs(best_r))) best = &d, best_r = r;
    }
    if (!best) continue;
    // r = n . (R(phi) p + t - a): dr/dt = n, dr/dphi = n . (d/dphi R(phi) p) = n . perp(R p).
    const Eigen::Vector3d J(best->outward.x(), best->outward.y(), best->outward.dot(Eigen::Vector2d(-rp.y(), rp.x())));
    const double w = std::abs(best_r) <= p.huber_m ? 1.0 : p.huber_m / std::abs(best_r);
    n.H += w * J * J.transpose();
    n.g += w * J * best_r;
    ++n.paired;
    n.sum_sq += best_r * best_r;
  }
  return n;
}

// Scaled coordinates s = (x, y, L phi), the heading counted as its arc at heading_length_m: x = S s.
Eigen::Matrix3d scaling(const EdgeMatchParams& p) { return Eigen::Vector3d(1.0, 1.0, 1.0 / p.heading_length_m).asDiagonal(); }

// The information of the pairs (per m^2 in the scaled coordinates), split into its
// eigen-directions; those known to max_sigma_m or better. `per_unit` turns the normal equations'
// sums into information: the paired points count as at most independent_points of point_sigma_m.
struct Fixed {
  std::vector<Eigen::Vector3d> directions;  // unit, scaled coordinates
  std::vector<double> information;          // 1 / sigma^2
  double per_unit = 0.0;
};
Fixed fixed_directions(const Normal& n, const EdgeMatchParams& p) {
  const Eigen::Matrix3d S = scaling(p);
  Fixed f;
  const double count = std::min(1.0, static_cast<double>(p.independent_points) / std::max(1, n.paired));
  f.per_unit = count / (p.point_sigma_m * p.point_sigma_m);
  const Eigen::Matrix3d info = f.per_unit * (S * n.H * S);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(info);
  for (int k = 0; k < 3; ++k) {
    const double lambda = es.eigenvalues()[k];
    if (!(lambda * p.max_sigma_m * p.max_sigma_m >= 1.0)) continue;
    f.directions.push_back(es.eigenvectors().col(k));
    f.information.push_back(lambda);
  }
  return f;
}
}  // namespace

EdgeMatch match_edges(const std::vector<SeenEdge>& seen, const Eigen::Vector3d& pose, const std::vector<DrawnEdge>& edges,
                      const EdgeMatchParams& p) {
  if (!pose.allFinite()) throw core::InputError("match_edges: the pose is not finite");
  EdgeMatch m;
  m.points = static_cast<int>(seen.size());
  m.pose = pose;
  const double L = p.heading_length_m;
  Eigen::Vector3d x = pose;
  Normal n;
  for (int it = 0; it < p.iterations; ++it) {
    n = accumulate(seen, x, edges, p);
    if (n.paired < p.min_points) break;
    // A Gauss-Newton step in the scaled coordinates, along the fixed directions only: the others
    // (along a pair of parallel edges) stay as the estimate has them.
    const Fixed f = fixed_directions(n, p);
    if (f.directions.empty()) break;
    const Eigen::Matrix3d S = scaling(p);
    const Eigen::Vector3d gs = S * n.g;  // gradient in scaled coordinates, unnormalised
    Eigen::Vector3d step_s = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < f.directions.size(); ++k)
      step_s -= f.directions[k] * (f.directions[k].dot(f.per_unit * gs) / f.information[k]);
    const Eigen::Vector3d step = S * step_s;
    x += step;
    if (step.head<2>().norm() < 1e-6 && std::abs(step[2]) < 1e-7) break;
  }
  n = accumulate(seen, x, edges, p);
  m.paired = n.paired;
  m.rms_m = n.paired ? std::sqrt(n.sum_sq / n.paired) : 0.0;
  if (n.paired < p.min_points) {
    m.reason = fmt::format("{} of {} seen edge points pair with a drawn edge (at least {} are needed)", n.paired, m.points, p.min_points);
    return m;
  }
  if (m.rms_m > p.max_rms_m) {
    m.status = EdgeMatchStatus::inconsistent;
    m.reason = fmt::format("the {} paired points lie {:.1f} mm (rms) from their drawn edges (at most {:.1f} mm)", n.paired, 1e3 * m.rms_m,
                           1e3 * p.max_rms_m);
    return m;
  }
  const Fixed f = fixed_directions(n, p);
  if (f.directions.empty()) {
    m.status = EdgeMatchStatus::unobservable;
    m.reason = fmt::format("the {} paired points fix no direction of the pose to {:.0f} mm", n.paired, 1e3 * p.max_sigma_m);
    return m;
  }
  const Eigen::Vector3d d = x - pose;
  if (d.head<2>().norm() > p.max_correction_m || std::abs(d[2]) > p.max_correction_rad) {
    m.status = EdgeMatchStatus::too_far;
    m.reason = fmt::format("the edges would move the estimate {:.1f} mm and {:.2f} deg (limits {:.0f} mm, {:.2f} deg)", 1e3 * d.head<2>().norm(),
                           d[2] * 180 / std::numbers::pi, 1e3 * p.max_correction_m, p.max_correction_rad * 180 / std::numbers::pi);
    return m;
  }
  m.status = EdgeMatchStatus::ok;
  m.pose = x;
  for (std::size_t k = 0; k < f.directions.size(); ++k) {
    const Eigen::Vector3d& v = f.directions[k];
    m.rows.emplace_back(v[0], v[1], L * v[2]);  // v . (x, y, L phi)
    m.sigmas.push_back(std::max(p.min_sigma_m, 1.0 / std::sqrt(f.information[k])));
  }
  return m;
}

}  // namespace ara::localization
