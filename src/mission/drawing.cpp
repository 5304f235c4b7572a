#include "ara/mission/drawing.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::mission {

namespace {

// Points along the outline of a member's face, every `step` m, in the world.
std::vector<Eigen::Vector3d> rim(const DrawnMember& m, double step) {
  std::vector<Eigen::Vector3d> pts;
  const auto& o = m.face.outline;
  for (std::size_t i = 0; i < o.size(); ++i) {
    const Eigen::Vector2d a = o[i], b = o[(i + 1) % o.size()];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      pts.push_back(m.T_world_member * Eigen::Vector3d(p.x(), p.y(), 0.0));
    }
  }
  return pts;
}

bool fits_footprint(const core::Region& face, double half_width) {
  Eigen::AlignedBox2d box;
  for (const auto& v : face.outline) box.extend(v);
  const double step = 0.01;
  for (double x = box.min().x(); x <= box.max().x(); x += step)
    for (double y = box.min().y(); y <= box.max().y(); y += step) {
      const Eigen::Vector2d p(x, y);
      if (face.contains(p) && face.distance_to_boundary(p) >= half_width - 1e-3) return true;
    }
  return false;
}

}  // namespace

int Drawing::find(const std::string& name) const {
  for (std::size_t i = 0; i < members.size(); ++i)
    if (members[i].name == name) return static_cast<int>(i);
  return -1;
}

void DrawingParams::validate() const {
  core::require_positive("drawing.link_gap_m", link_gap_m);
  core::require_positive("drawing.footprint_length", footprint_length);
  core::require_positive("drawing.footprint_width", footprint_width);
}

void connect(Drawing& d, const DrawingParams& p) {
  p.validate();
  if (d.members.empty()) throw core::InputError("mission: the drawing has no members");
  std::set<std::string> names;
  for (const auto& m : d.members)
    if (!names.insert(m.name).second) throw core::InputError(fmt::format("mission: the drawing names member '{}' twice", m.name));
  const std::size_t n = d.members.size();
  std::vector<std::vector<Eigen::Vector3d>> rims(n);
  for (std::size_t i = 0; i < n; ++i) {
    rims[i] = rim(d.members[i], 0.02);
    d.members[i].standable = fits_footprint(d.members[i].face, 0.5 * p.footprint_width);
  }
  d.links.assign(n, {});
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& a : rims[i])
        for (const auto& b : rims[j]) best = std::min(best, (a - b).squaredNorm());
      if (std::sqrt(best) < p.link_gap_m) {
        d.links[i].push_back(static_cast<int>(j));
        d.links[j].push_back(static_cast<int>(i));
      }
    }
}

int member_at(const Drawing& d, const Eigen::Vector3d& p, double tol) {
  int best = -1;
  double best_off = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < d.members.size(); ++i) {
    const DrawnMember& m = d.members[i];
    const Eigen::Vector3d q = m.T_world_member.inverse() * p;
    if (std::abs(q.z()) > tol) continue;
    const Eigen::Vector2d uv = q.head<2>();
    if (!m.face.contains(uv) && m.face.distance_to_boundary(uv) > tol) continue;
    if (std::abs(q.z()) < best_off) best_off = std::abs(q.z()), best = static_cast<int>(i);
  }
  return best;
}

std::vector<planning::Mesh> environment_in(const Drawing& d, const Eigen::Isometry3d& T_world_base) {
  const Eigen::Isometry3d T_base_world = T_world_base.inverse();
  std::vector<planning::Mesh> env;
  for (const auto& m : d.members) {
    planning::Mesh mesh = m.mesh;
    for (auto& v : mesh.vertices) v = T_base_world * v;
    env.push_back(std::move(mesh));
  }
  return env;
}

std::vector<int> plan_route(const Drawing& d, int start, std::optional<int> goal) {
  const int n = static_cast<int>(d.members.size());
  if (start < 0 || start >= n) throw core::InputError(fmt::format("mission: route start {} is not a member", start));
  if (goal && (*goal < 0 || *goal >= n)) throw core::InputError(fmt::format("mission: route goal {} is not a member", *goal));
  auto centre = [&](int i) { return d.members[i].T_world_member.translation(); };
  if (goal) {  // breadth-first: the chain with the fewest steps
    std::vector<int> parent(n, -2);
    std::deque<int> open{start};
    parent[start] = -1;
    while (!open.empty()) {
      const int i = open.front();
      open.pop_front();
      for (int j : d.links[i])
        if (parent[j] == -2) parent[j] = i, open.push_back(j);
    }
    if (parent[*goal] == -2) return {};
    std::vector<int> chain;
    for (int i = *goal; i != -1; i = parent[i])
      if (d.members[i].standable || i == start) chain.push_back(i);
    std::reverse(chain.begin(), chain.end());
    return chain;
  }
  std::vector<int> order;
  std::vector<bool> seen(n, false);
  // Depth-first from start, nearest linked member first; non-standable members are stepped over.
  std::vector<int> stack{start};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    if (seen[i]) continue;
    seen[i] = true;
    if (d.members[i].standable || i == start) order.push_back(i);
    std::vector<int> next = d.links[i];
    std::sort(next.begin(), next.end(), [&](int a, int b) { return (centre(a) - centre(i)).norm() > (centre(b) - centre(i)).norm(); });
    for (int j : next)
      if (!seen[j]) stack.push_back(j);
  }
  return order;
}

}  // namespace ara::mission
