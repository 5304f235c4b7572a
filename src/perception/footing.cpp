#include "ara/perception/footing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "ara/core/validate.hpp"

namespace ara::perception {

void FootingParams::validate() const {
  core::require_positive("footing.length", length);
  core::require_positive("footing.width", width);
  core::require_in_range("footing.cell", cell, 1e-4, 0.1);
  core::require_non_negative("footing.hole_close", hole_close);
  core::require_non_negative("footing.safety_margin", safety_margin);
  core::require_in_range("footing.yaw_step_deg", yaw_step_deg, 0.5, 90);
  core::require_non_negative("footing.margin_saturation", margin_saturation);
  core::require_non_negative("footing.candidate_separation", candidate_separation);
  core::require_in_range("footing.max_candidates_per_surface", max_candidates_per_surface, 1, 1000);
}

namespace {
// Slack of the grid, in cells, taken off every clearance so that it is conservative: the steel edge
// lies up to half a cell beyond the last occupied cell centre, nearest-neighbour rotation moves
// samples by up to sqrt(2)/2 cell, and the window samples the rectangle at cell centres
// (another sqrt(2)/2 at its border).
constexpr double kSlackCells = 0.5 + std::numbers::sqrt2;

struct Candidate {
  double score_margin;  // saturated clearance
  double distance;      // to the reference
  double margin;
  Eigen::Vector2d uv;
  double yaw;
  bool better_than(const Candidate& o) const {
    if (score_margin != o.score_margin) return score_margin > o.score_margin;
    return distance < o.distance;
  }
};
}  // namespace

void FootingFinder::find(const Surface& s, int surface_index, const FootingParams& p, const Eigen::Vector3d& reference,
                         std::vector<Footprint>& out) {
  if (s.inliers.size() < 3) return;
  const double cell = p.cell;
  // Support grid in plane coordinates, padded so that every rotation keeps the steel inside.
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const auto& q : s.inliers) {
    const Eigen::Vector3d d = q.cast<double>() - s.centroid;
    umin = std::min(umin, d.dot(s.axis_u)), umax = std::max(umax, d.dot(s.axis_u));
    vmin = std::min(vmin, d.dot(s.axis_v)), vmax = std::max(vmax, d.dot(s.axis_v));
  }
  // A surface smaller than the footprint in its longest extent cannot hold it.
  if (std::hypot(umax - umin, vmax - vmin) < std::min(p.length, p.width)) return;
  const int pad = 4;
  const int w0 = static_cast<int>((umax - umin) / cell) + 1 + 2 * pad, h0 = static_cast<int>((vmax - vmin) / cell) + 1 + 2 * pad;
  if (static_cast<double>(w0) * h0 > 1.6e7) return;  // absurd extent: corrupt points
  // Square canvas of the grid's diagonal, so that rotations about its centre lose nothing.
  const int side = static_cast<int>(std::ceil(std::hypot(w0, h0))) + 2;
  const int ox = (side - w0) / 2 + pad, oy = (side - h0) / 2 + pad;
  cv::Mat support = cv::Mat::zeros(side, side, CV_8U);
  for (const auto& q : s.inliers) {
    const Eigen::Vector3d d = q.cast<double>() - s.centroid;
    const int c = static_cast<int>((d.dot(s.axis_u) - umin) / cell) + ox, r = static_cast<int>((d.dot(s.axis_v) - vmin) / cell) + oy;
    support.at<std::uint8_t>(r, c) = 255;
  }
  // Close holes narrower than hole_close (gaps between voxel centroids, dropout); wider holes stay.
  const int k = std::max(1, static_cast<int>(std::lround(p.hole_close / cell))) | 1;
  if (k > 1) cv::morphologyEx(support, support, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  // Distance of every supported cell centre to the nearest unsupported one (cells).
  cv::Mat dist;
  cv::distanceTransform(support, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);

  // The footprint window: cells whose centres the rectangle's sampled interior covers.
  const int kl = static_cast<int>(std::ceil(p.length / cell)) | 1;
  const int kw = static_cast<int>(std::ceil(p.width / cell)) | 1;
  const cv::Mat window = cv::getStructuringElement(cv::MORPH_RECT, {kl, kw});
  const double to_uv_u = umin - ox * cell + 0.5 * cell, to_uv_v = vmin - oy * cell + 0.5 * cell;
  const cv::Point2f centre(side / 2.0f, side / 2.0f);
  const double ref_u = (reference - s.centroid).dot(s.axis_u), ref_v = (reference - s.centroid).dot(s.axis_v);

  // Best candidate per bin of candidate_separation, over all yaws.
  const double bin = std::max(p.candidate_separation, cell);
  const int bins_x = static_cast<int>(side * cell / bin) + 1, bins_y = bins_x;
  std::vector<Candidate> best_in_bin(static_cast<std::size_t>(bins_x) * bins_y, Candidate{-1, 0, 0, Eigen::Vector2d::Zero(), 0});
  cv::Mat rotated, minimum;
  const int yaws = std::max(1, static_cast<int>(std::lround(180.0 / p.yaw_step_deg)));
  for (int y = 0; y < yaws; ++y) {
    const double yaw_deg = 180.0 * y / yaws;
    // Rotated image R(x) = dist(M^-1 x): its rows and columns follow the foot's length and width.
    const cv::Mat m = cv::getRotationMatrix2D(centre, yaw_deg, 1.0);
    cv::warpAffine(dist, rotated, m, dist.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    cv::erode(rotated, minimum, window, {-1, -1}, 1, cv::BORDER_CONSTANT, 0);
    cv::Mat inverse;
    cv::invertAffineTransform(m, inverse);
    const double* iv = inverse.ptr<double>(0);
    const double* iv2 = inverse.ptr<double>(1);
    for (int r = 0; r < side; ++r) {
      const float* row = minimum.ptr<float>(r);
      for (int c = 0; c < side; ++c) {
        const double margin = (row[c] - kSlackCells) * cell;  // the window's outer cell centres lie on the footprint's edge
        if (margin < p.safety_margin) continue;
        const double gx = iv[0] * c + iv[1] * r + iv[2], gy = iv2[0] * c + iv2[1] * r + iv2[2];
        const Eigen::Vector2d uv(to_uv_u + gx * cell, to_uv_v + gy * cell);
        const Candidate cand{std::min(margin, p.margin_saturation), std::hypot(uv.x() - ref_u, uv.y() - ref_v), margin, uv,
                             yaw_deg * std::numbers::pi / 180.0};
        const int bx = std::clamp(static_cast<int>((gx * cell) / bin), 0, bins_x - 1);
        const int by = std::clamp(static_cast<int>((gy * cell) / bin), 0, bins_y - 1);
        Candidate& slot = best_in_bin[static_cast<std::size_t>(by) * bins_x + bx];
        if (slot.score_margin < 0 || cand.better_than(slot)) slot = cand;
      }
    }
  }
  std::vector<Candidate> all;
  for (const auto& c : best_in_bin)
    if (c.score_margin >= 0) all.push_back(c);
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.better_than(b); });
  std::vector<Candidate> kept;
  for (const auto& c : all) {
    if (static_cast<int>(kept.size()) >= p.max_candidates_per_surface) break;
    bool far = true;
    for (const auto& k2 : kept) far = far && (c.uv - k2.uv).norm() >= p.candidate_separation;
    if (far) kept.push_back(c);
  }
  for (const auto& c : kept) {
    // warpAffine maps grid point g to M g; the window's x (the foot's length) is M^-1 (1, 0) =
    // (cos yaw, sin yaw) in grid (u, v) coordinates.
    const Eigen::Vector3d x_axis = std::cos(c.yaw) * s.axis_u + std::sin(c.yaw) * s.axis_v;
    Footprint f;
    f.pose.linear().col(0) = x_axis;
    f.pose.linear().col(2) = s.normal;
    f.pose.linear().col(1) = s.normal.cross(x_axis);
    f.pose.translation() = s.centroid + c.uv.x() * s.axis_u + c.uv.y() * s.axis_v;
    f.margin_m = c.margin;
    f.surface = surface_index;
    out.push_back(f);
  }
}

}  // namespace ara::perception
