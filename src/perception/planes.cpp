#include "ara/perception/planes.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "ara/core/random.hpp"
#include "ara/core/validate.hpp"

namespace ara::perception {

void PlaneParams::validate() const {
  core::require_positive("planes.distance_threshold", distance_threshold);
  core::require_in_range("planes.max_iterations", max_iterations, 1, 1e6);
  core::require_in_range("planes.confidence", confidence, 0.5, 0.999999);
  core::require_in_range("planes.max_planes", max_planes, 1, 100);
  core::require_in_range("planes.min_plane_points", min_plane_points, 3, 1e9);
  core::require_positive("planes.piece_cell", piece_cell);
  core::require_in_range("planes.min_piece_points", min_piece_points, 3, 1e9);
}

namespace {

void orthonormal_axes(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = n.cross(helper).normalized();
  v = n.cross(u);
}

}  // namespace

bool fit_plane(const Points& points, const Eigen::Vector3d& towards, Eigen::Vector3d& centroid, Eigen::Vector3d& normal) {
  if (points.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  normal = eig.eigenvectors().col(0).normalized();
  if (normal.dot(towards - mean) < 0) normal = -normal;
  centroid = mean;
  return true;
}

void PlaneDetector::detect(const Points& points, const PlaneParams& params, std::vector<Surface>& surfaces) {
  surfaces.clear();
  x_.clear(), y_.clear(), z_.clear();
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    x_.push_back(p.x()), y_.push_back(p.y()), z_.push_back(p.z());
  }
  core::SplitMix64 rng{params.seed};
  const float thr = static_cast<float>(params.distance_threshold);
  for (int plane = 0; plane < params.max_planes; ++plane) {
    const std::size_t n = x_.size();
    if (n < static_cast<std::size_t>(params.min_plane_points)) break;
    // RANSAC: three random points per hypothesis, adaptive number of iterations.
    std::size_t best_count = 0;
    float best_n[3] = {0, 0, 1}, best_d = 0;
    int needed = params.max_iterations;
    for (int it = 0; it < needed && it < params.max_iterations; ++it) {
      const std::size_t a = rng.below(n), b = rng.below(n), c = rng.below(n);
      if (a == b || b == c || a == c) continue;
      const Eigen::Vector3f pa(x_[a], y_[a], z_[a]), pb(x_[b], y_[b], z_[b]), pc(x_[c], y_[c], z_[c]);
      Eigen::Vector3f nrm = (pb - pa).cross(pc - pa);
      const float len = nrm.norm();
      if (len < 1e-9f) continue;
      nrm /= len;
      const float d = -nrm.dot(pa);
      std::size_t count = 0;
      for (std::size_t i = 0; i < n; ++i) count += std::abs(nrm.x() * x_[i] + nrm.y() * y_[i] + nrm.z() * z_[i] + d) < thr;
      if (count > best_count) {
        best_count = count;
        best_n[0] = nrm.x(), best_n[1] = nrm.y(), best_n[2] = nrm.z(), best_d = d;
        const double w = static_cast<double>(count) / n;
        const double denom = std::log(1.0 - w * w * w);
        if (denom < 0) needed = static_cast<int>(std::ceil(std::log(1.0 - params.confidence) / denom));
      }
    }
    if (best_count < static_cast<std::size_t>(params.min_plane_points)) break;
    // Refine by least squares on the inliers, twice (inliers of the refined plane, then refit).
    Eigen::Vector3d centroid, normal;
    for (int refine = 0; refine < 2; ++refine) {
      inlier_.assign(n, 0);
      plane_points_.clear();
      for (std::size_t i = 0; i < n; ++i) {
        if (std::abs(best_n[0] * x_[i] + best_n[1] * y_[i] + best_n[2] * z_[i] + best_d) < thr) {
          inlier_[i] = 1;
          plane_points_.emplace_back(x_[i], y_[i], z_[i]);
        }
      }
      if (!fit_plane(plane_points_, Eigen::Vector3d::Zero(), centroid, normal)) break;
      best_n[0] = static_cast<float>(normal.x()), best_n[1] = static_cast<float>(normal.y());
      best_n[2] = static_cast<float>(normal.z()), best_d = static_cast<float>(-normal.dot(centroid));
    }
    if (plane_points_.size() < static_cast<std::size_t>(params.min_plane_points)) break;
    // Remove the plane's points from the pool.
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (inlier_[i]) continue;
      x_[k] = x_[i], y_[k] = y_[i], z_[k] = z_[i];
      ++k;
    }
    x_.resize(k), y_.resize(k), z_.resize(k);

    // Connected pieces on a grid in plane coordinates (8-connectivity).
    Eigen::Vector3d u, v;
    orthonormal_axes(normal, u, v);
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (const auto& p : plane_points_) {
      const Eigen::Vector3d d = p.cast<double>() - centroid;
      umin = std::min(umin, d.dot(u)), umax = std::max(umax, d.dot(u));
      vmin = std::min(vmin, d.dot(v)), vmax = std::max(vmax, d.dot(v));
    }
    const double cell = params.piece_cell;
    const int cols = static_cast<int>((umax - umin) / cell) + 3, rows = static_cast<int>((vmax - vmin) / cell) + 3;
    if (static_cast<double>(cols) * rows > 4e7) continue;  // absurd extent (corrupt points): skip the plane
    cv::Mat occupied = cv::Mat::zeros(rows, cols, CV_8U);
    std::vector<int> cell_of(plane_points_.size());
    for (std::size_t i = 0; i < plane_points_.size(); ++i) {
      const Eigen::Vector3d d = plane_points_[i].cast<double>() - centroid;
      const int c = static_cast<int>((d.dot(u) - umin) / cell) + 1, r = static_cast<int>((d.dot(v) - vmin) / cell) + 1;
      occupied.at<std::uint8_t>(r, c) = 255;
      cell_of[i] = r * cols + c;
    }
    cv::Mat labels;
    const int count = cv::connectedComponents(occupied, labels, 8, CV_32S);
    const std::size_t first = surfaces.size();
    surfaces.resize(first + count - 1);
    for (std::size_t i = 0; i < plane_points_.size(); ++i) {
      const int label = labels.at<int>(cell_of[i] / cols, cell_of[i] % cols);
      surfaces[first + label - 1].inliers.push_back(plane_points_[i]);
    }
    std::vector<int> cells_per_label(count, 0);
    std::vector<Eigen::Vector2d> cell_sum(count, Eigen::Vector2d::Zero());
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const int label = labels.at<int>(r, c);
        ++cells_per_label[label];
        cell_sum[label] += Eigen::Vector2d(umin + (c - 1 + 0.5) * cell, vmin + (r - 1 + 0.5) * cell);
      }
    for (int label = 1; label < count; ++label) {
      Surface& s = surfaces[first + label - 1];
      s.plane = plane;
      s.area_m2 = cells_per_label[label] * cell * cell;
      if (!fit_plane(s.inliers, Eigen::Vector3d::Zero(), s.centroid, s.normal)) s.normal = normal, s.centroid = centroid;
      orthonormal_axes(s.normal, s.axis_u, s.axis_v);
      const Eigen::Vector2d uv = cell_sum[label] / cells_per_label[label];
      const Eigen::Vector3d a = centroid + uv.x() * u + uv.y() * v;
      s.area_centroid = a - s.normal.dot(a - s.centroid) * s.normal;
    }
    surfaces.erase(std::remove_if(surfaces.begin() + first, surfaces.end(),
                                  [&](const Surface& s) { return s.inliers.size() < static_cast<std::size_t>(params.min_piece_points); }),
                   surfaces.end());
  }
}

}  // namespace ara::perception
