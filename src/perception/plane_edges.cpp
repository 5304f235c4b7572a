#include "ara/perception/plane_edges.hpp"

#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::perception {

void PlaneEdgeParams::validate() const {
  core::require_in_range("plane_edges.stride", stride, 1, 64);
  core::require_in_range("plane_edges.run", run, 1, 64);
  core::require_positive("plane_edges.on_tolerance_m", on_tolerance_m);
  core::require_positive("plane_edges.behind_m", behind_m);
}

namespace {
enum : std::uint8_t { kUnknown = 0, kOn = 1, kOff = 2 };
}

std::vector<PlaneEdgePoint> plane_edges(const core::Cloud& cloud, const core::CameraIntrinsics& K, const Eigen::Vector3d& on_plane,
                                        const Eigen::Vector3d& normal, double min_depth, double max_depth, const PlaneEdgeParams& p) {
  p.validate();
  if (!cloud.organised() || cloud.width != K.width || cloud.height != K.height || cloud.size() != static_cast<std::size_t>(K.width) * K.height)
    throw core::InputError(fmt::format("plane_edges: the cloud ({} x {}) is not organised at the camera's {} x {}", cloud.width, cloud.height,
                                       K.width, K.height));
  if (!on_plane.allFinite() || !normal.allFinite() || normal.norm() < 1e-9) throw core::InputError("plane_edges: the plane is not finite");
  const Eigen::Vector3d n = normal.normalized();
  const double nc = n.dot(on_plane);
  const int cols = (K.width + p.stride - 1) / p.stride, rows = (K.height + p.stride - 1) / p.stride;
  std::vector<std::uint8_t> state(static_cast<std::size_t>(cols) * rows, kUnknown);
  std::vector<Eigen::Vector3d> at(state.size());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int u = c * p.stride, v = r * p.stride;
      const Eigen::Vector3d d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      const double nd = n.dot(d);
      if (std::abs(nd) < 1e-9) continue;
      const double t = nc / nd;  // the plane's point t d: its depth is t
      if (!(t >= min_depth && t <= max_depth)) continue;
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      at[i] = t * d;
      const Eigen::Vector3f& q = cloud.at(u, v);
      if (!q.allFinite()) {
        state[i] = kOff;  // no return where the steel would be
      } else if (std::abs(n.dot(q.cast<double>()) - nc) < p.on_tolerance_m) {
        state[i] = kOn;
      } else if (q.z() > t + p.behind_m) {
        state[i] = kOff;  // the ray passed the plane
      }
    }
  std::vector<PlaneEdgePoint> out;
  // Along a line of samples i0 + k * step, k in [0, count): runs of on, then of off, either way.
  auto scan = [&](std::size_t i0, std::ptrdiff_t step, int count) {
    for (int k = p.run - 1; k + p.run < count; ++k) {
      for (int sense : {1, -1}) {
        // The last on sample at k (sense 1) or k + 1 (sense -1), the off run beyond it.
        const int on_k = sense > 0 ? k : k + 1;
        bool edge = true;
        for (int j = 0; j < p.run && edge; ++j) {
          const int kon = on_k - sense * j, koff = on_k + sense * (j + 1);
          if (kon < 0 || kon >= count || koff < 0 || koff >= count) edge = false;
          else
            edge = state[i0 + kon * step] == kOn && state[i0 + koff * step] == kOff;
        }
        if (!edge) continue;
        const Eigen::Vector3d& a = at[i0 + on_k * step];
        const Eigen::Vector3d& b = at[i0 + (on_k + sense) * step];
        Eigen::Vector3d dir = b - a;
        dir -= n.dot(dir) * n;
        if (dir.norm() < 1e-9) continue;
        out.push_back({0.5 * (a + b), dir.normalized()});
      }
    }
  };
  for (int r = 0; r < rows; ++r) scan(static_cast<std::size_t>(r) * cols, 1, cols);
  for (int c = 0; c < cols; ++c) scan(static_cast<std::size_t>(c), cols, rows);
  return out;
}

}  // namespace ara::perception
