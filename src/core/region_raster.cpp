#include "ara/core/region_raster.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ara::core {
namespace {

using Segment = std::array<Eigen::Vector2d, 2>;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

// Proper crossing of segments pq and ab (touching configurations have measure zero for queries).
bool crosses(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double d1 = cross(a, b, p), d2 = cross(a, b, q), d3 = cross(p, q, a), d4 = cross(p, q, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

}  // namespace

RegionRaster::RegionRaster(const Region& region, double resolution) {
  if (!(resolution > 0) || !std::isfinite(resolution)) throw std::invalid_argument("RegionRaster: resolution must be > 0");
  if (const auto why = region.validity_error()) throw std::invalid_argument("RegionRaster: " + *why);
  Eigen::Vector2d lo = region.outline.front(), hi = region.outline.front();
  for (const auto& p : region.outline) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  resolution_ = resolution;
  inv_resolution_ = 1.0 / resolution;
  // One cell of margin on every side so that edges never lie on the grid's border.
  origin_ = lo - Eigen::Vector2d::Constant(resolution);
  cols_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution)) + 2;
  rows_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution)) + 2;
  const std::size_t n = static_cast<std::size_t>(cols_) * rows_;
  flags_.assign(n, 0);

  std::vector<Segment> all_edges;
  auto add_ring = [&](const Polygon2& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i) all_edges.push_back({ring[i], ring[(i + 1) % ring.size()]});
  };
  add_ring(region.outline);
  for (const auto& h : region.holes) add_ring(h);

  // Cell centres: even-odd scanline fill along each row's centre line.
  std::vector<double> xs;
  for (int r = 0; r < rows_; ++r) {
    const double y = origin_.y() + (r + 0.5) * resolution_;
    xs.clear();
    for (const auto& [a, b] : all_edges)
      if ((a.y() > y) != (b.y() > y)) xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int c0 = std::max(0, static_cast<int>(std::ceil((xs[k] - origin_.x()) * inv_resolution_ - 0.5)));
      const int c1 = std::min(cols_ - 1, static_cast<int>(std::floor((xs[k + 1] - origin_.x()) * inv_resolution_ - 0.5)));
      for (int c = c0; c <= c1; ++c) flags_[static_cast<std::size_t>(r) * cols_ + c] |= kInside;
    }
  }

  // Cells crossed by each edge (grid traversal, widened by a hair so that no crossed cell is missed).
  std::vector<std::vector<std::uint32_t>> cell_edges;
  boundary_index_.assign(n, 0);
  const double eps = 1e-9 * resolution_;
  for (std::uint32_t e = 0; e < all_edges.size(); ++e) {
    const auto& [a, b] = all_edges[e];
    const Eigen::Vector2d lo_e = a.cwiseMin(b) - Eigen::Vector2d::Constant(eps);
    const Eigen::Vector2d hi_e = a.cwiseMax(b) + Eigen::Vector2d::Constant(eps);
    const int c0 = static_cast<int>(std::floor((lo_e.x() - origin_.x()) * inv_resolution_));
    const int c1 = static_cast<int>(std::floor((hi_e.x() - origin_.x()) * inv_resolution_));
    const int r0 = static_cast<int>(std::floor((lo_e.y() - origin_.y()) * inv_resolution_));
    const int r1 = static_cast<int>(std::floor((hi_e.y() - origin_.y()) * inv_resolution_));
    const Eigen::Vector2d d = b - a;
    for (int r = r0; r <= r1; ++r) {
      // The part of the edge within this row's y-band gives the columns it spans.
      double x_lo = lo_e.x(), x_hi = hi_e.x();
      if (std::abs(d.y()) > 0) {
        const double y_lo = origin_.y() + r * resolution_ - eps, y_hi = y_lo + resolution_ + 2 * eps;
        double t0 = (y_lo - a.y()) / d.y(), t1 = (y_hi - a.y()) / d.y();
        if (t0 > t1) std::swap(t0, t1);
        t0 = std::max(t0, 0.0);
        t1 = std::min(t1, 1.0);
        if (t0 > t1) continue;
        x_lo = std::min(a.x() + t0 * d.x(), a.x() + t1 * d.x()) - eps;
        x_hi = std::max(a.x() + t0 * d.x(), a.x() + t1 * d.x()) + eps;
      }
      const int ca = std::max(c0, static_cast<int>(std::floor((x_lo - origin_.x()) * inv_resolution_)));
      const int cb = std::min(c1, static_cast<int>(std::floor((x_hi - origin_.x()) * inv_resolution_)));
      for (int c = ca; c <= cb; ++c) {
        const std::size_t i = static_cast<std::size_t>(r) * cols_ + c;
        if (!(flags_[i] & kBoundary)) {
          flags_[i] |= kBoundary;
          boundary_index_[i] = static_cast<std::uint32_t>(cell_edges.size());
          cell_edges.emplace_back();
        }
        cell_edges[boundary_index_[i]].push_back(e);
      }
    }
  }
  offsets_.reserve(cell_edges.size() + 1);
  offsets_.push_back(0);
  for (const auto& list : cell_edges) {
    for (const auto e : list) edges_.push_back(all_edges[e]);
    offsets_.push_back(static_cast<std::uint32_t>(edges_.size()));
  }
}

bool RegionRaster::contains_near_edge(const Eigen::Vector2d& p, int c, int r, std::size_t i) const {
  // Walk from the cell centre (whose state is known) to p; only this cell's edges can be crossed.
  const Eigen::Vector2d centre = cell_centre(c, r);
  bool in = flags_[i] & kInside;
  const std::uint32_t k = boundary_index_[i];
  for (std::uint32_t j = offsets_[k]; j < offsets_[k + 1]; ++j)
    if (crosses(centre, p, edges_[j][0], edges_[j][1])) in = !in;
  return in;
}

}  // namespace ara::core
