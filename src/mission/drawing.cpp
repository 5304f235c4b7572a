#include "ara/mission/drawing.hpp"

#include <algorithm>
#include <cmath>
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
  const Eigen::AlignedBox2d box = face.bounds();
  const double step = 0.01;
  for (double x = box.min().x(); x <= box.max().x(); x += step)
    for (double y = box.min().y(); y <= box.max().y(); y += step) {
      const Eigen::Vector2d p(x, y);
      if (face.contains(p) && face.distance_to_boundary(p) >= half_width - 1e-3) return true;
    }
  return false;
}

// A point the swinging foot can come to from member m's side: in front of m's face plane, or off
// the face beyond its edge (a step down past the end of a plate). A point behind the face and under
// it can only be reached around the member's edge, which an inch-worm step cannot do.
bool reachable_from(const DrawnMember& m, const Eigen::Vector3d& p, double tol) {
  const Eigen::Vector3d q = m.T_world_member.inverse() * p;
  if (q.z() >= -tol) return true;
  const Eigen::Vector2d uv = q.head<2>();
  return !m.face.contains(uv) && m.face.distance_to_boundary(uv) > tol;
}

bool in_front(const DrawnMember& m, const Eigen::Vector3d& p, double tol) { return (m.T_world_member.inverse() * p).z() >= -tol; }

// The centre of a member's face (of its outline's bounding box), in the world.
Eigen::Vector3d centre(const DrawnMember& m) {
  const Eigen::AlignedBox2d box = m.face.bounds();
  return m.T_world_member * Eigen::Vector3d(box.center().x(), box.center().y(), 0.0);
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
      Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
      for (const auto& a : rims[i])
        for (const auto& b : rims[j])
          if ((a - b).squaredNorm() < best) best = (a - b).squaredNorm(), pa = a, pb = b;
      // Near, and a step or a concave corner. Parallel faces (a step past a plate's end): each one's
      // nearest edge in front of the other's plane or beyond its edge. Faces at an angle (floor and
      // wall): each one's centre in front of the other's plane, so a web under its flange is not
      // linked to the flange's top face, nor to a plate beyond the girder's end.
      if (std::sqrt(best) >= p.link_gap_m) continue;
      const DrawnMember &mi = d.members[i], &mj = d.members[j];
      const bool parallel = std::abs(mi.T_world_member.linear().col(2).dot(mj.T_world_member.linear().col(2))) > 0.9;
      const bool linked = parallel ? reachable_from(mi, pb, 0.005) && reachable_from(mj, pa, 0.005)
                                   : in_front(mi, centre(mj), 0.02) && in_front(mj, centre(mi), 0.02);
      if (linked) {
        d.links[i].push_back(static_cast<int>(j));
        d.links[j].push_back(static_cast<int>(i));
      }
    }
}

std::optional<Eigen::Isometry3d> camera_on_face(const Eigen::Isometry3d& T_world_camera, const Eigen::Isometry3d& T_world_member,
                                                const Eigen::Vector3d& p, const Eigen::Vector3d& n, double max_tilt_rad) {
  const Eigen::Vector3d nm = T_world_member.linear().col(2);
  Eigen::Vector3d n_world = (T_world_camera.linear() * n).normalized();
  if (n_world.dot(nm) < 0) n_world = -n_world;
  if (!n_world.allFinite() || std::acos(std::clamp(n_world.dot(nm), -1.0, 1.0)) > max_tilt_rad) return std::nullopt;
  const Eigen::Vector3d p_world = T_world_camera * p;
  return Eigen::Translation3d(p_world + nm * nm.dot(T_world_member.translation() - p_world)) * Eigen::Quaterniond::FromTwoVectors(n_world, nm) *
         Eigen::Translation3d(-p_world) * T_world_camera;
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
