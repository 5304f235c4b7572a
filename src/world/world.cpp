#include "ara/world/world.hpp"

#include <set>

#include <fmt/format.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/world/builders.hpp"
#include "ara/world/marker.hpp"

namespace ara::world {

using core::InputError;

int World::member_index(const std::string& name) const {
  for (size_t i = 0; i < members.size(); ++i)
    if (members[i].name == name) return static_cast<int>(i);
  return -1;
}

const View& World::view(const std::string& name) const {
  std::string known;
  for (const auto& v : views) {
    if (v.name == name) return v;
    known += (known.empty() ? "" : ", ") + v.name;
  }
  throw InputError(fmt::format("no view named '{}' in the world (views: {})", name, known.empty() ? "none" : known));
}

Eigen::Isometry3d marker_pose(const World& world, const Marker& marker) {
  const int i = world.member_index(marker.member);
  if (i < 0) throw InputError(fmt::format("marker {}: no member '{}'", marker.id, marker.member));
  return world.members[i].pose * core::pose_from_xyz_rpy({marker.xy.x(), marker.xy.y(), 0}, {0, 0, marker.yaw});
}

MemberMesh member_mesh(const Member& m) {
  const core::Triangulation tri = core::triangulate(m.face);
  const int n = static_cast<int>(tri.vertices.size());
  MemberMesh out;
  for (int layer = 0; layer < 2; ++layer)
    for (const auto& v : tri.vertices) out.vertices.push_back(m.pose * Eigen::Vector3d(v.x(), v.y(), layer ? -m.thickness : 0.0));
  for (const auto& t : tri.triangles) {
    out.triangles.push_back(t);
    out.triangles.push_back({t[0] + n, t[2] + n, t[1] + n});
  }
  // Side walls: two triangles per boundary edge of the outline and of every hole.
  int start = 0;
  auto ring = [&](std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      const int a = start + static_cast<int>(i), b = start + static_cast<int>((i + 1) % count);
      out.triangles.push_back({a, b, b + n});
      out.triangles.push_back({a, b + n, a + n});
    }
    start += static_cast<int>(count);
  };
  ring(m.face.outline.size());
  for (const auto& h : m.face.holes) ring(h.size());
  return out;
}

Eigen::Vector3d to_member(const Member& member, const Eigen::Vector3d& p_world) {
  return member.pose.inverse() * p_world;
}

bool on_top_face(const Member& member, const Eigen::Vector3d& p_world, double tol) {
  const Eigen::Vector3d p = to_member(member, p_world);
  return std::abs(p.z()) <= tol && member.face.contains(p.head<2>());
}

void validate(const World& world) {
  std::set<std::string> names;
  for (const Member& m : world.members) {
    if (m.name.empty()) throw InputError("a member has an empty name");
    if (!names.insert(m.name).second) throw InputError(fmt::format("member '{}': duplicate name", m.name));
    if (!std::isfinite(m.thickness) || m.thickness <= 0)
      throw InputError(fmt::format("member '{}': thickness must be > 0, got {}", m.name, m.thickness));
    if (!m.pose.matrix().allFinite()) throw InputError(fmt::format("member '{}': pose is not finite", m.name));
    if (const auto why = m.face.validity_error()) throw InputError(fmt::format("member '{}': {}", m.name, *why));
    if (m.corrosion) {
      if (!(m.corrosion->coverage >= 0 && m.corrosion->coverage <= 1))
        throw InputError(
            fmt::format("member '{}': corrosion coverage must be in [0, 1], got {}", m.name, m.corrosion->coverage));
      if (!(m.corrosion->scale > 0))
        throw InputError(fmt::format("member '{}': corrosion scale must be > 0, got {}", m.name, m.corrosion->scale));
    }
  }
  for (size_t i = 0; i < world.markers.size(); ++i) {
    const Marker& k = world.markers[i];
    const std::string what = fmt::format("marker {} (id {}) on member '{}'", i, k.id, k.member);
    const auto dict_size = dictionary_size(k.dictionary);
    if (!dict_size) throw InputError(fmt::format("{}: unknown dictionary '{}'", what, k.dictionary));
    if (k.id < 0 || k.id >= *dict_size)
      throw InputError(fmt::format("{}: id outside {} (0..{})", what, k.dictionary, *dict_size - 1));
    const int idx = world.member_index(k.member);
    if (idx < 0) throw InputError(fmt::format("{}: no such member", what));
    if (!(k.size > 0)) throw InputError(fmt::format("{}: size must be > 0, got {}", what, k.size));
    // The decal with its white quiet zone must lie on steel.
    const auto pattern = marker_pattern(k.dictionary, k.id);
    const double half = k.size / 2 * (pattern.side + 2.0) / pattern.side;
    const Eigen::Rotation2Dd rot(k.yaw);
    const core::Region& face = world.members[idx].face;
    for (const auto& c : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
      const Eigen::Vector2d corner = k.xy + rot * (half * c);
      if (!face.contains(corner)) throw InputError(fmt::format("{}: the decal is not fully on the member's face", what));
    }
    for (const auto& hole : face.holes)
      if (core::overlaps(hole, core::Polygon2{k.xy + rot * Eigen::Vector2d(-half, -half),
                                               k.xy + rot * Eigen::Vector2d(half, -half),
                                               k.xy + rot * Eigen::Vector2d(half, half),
                                               k.xy + rot * Eigen::Vector2d(-half, half)}))
        throw InputError(fmt::format("{}: the decal covers a hole", what));
  }
  std::set<std::string> view_names;
  for (const View& v : world.views)
    if (!view_names.insert(v.name).second) throw InputError(fmt::format("view '{}': duplicate name", v.name));
}

namespace {

Eigen::Isometry3d read_member_pose(const core::YamlMap& map) { return core::read_pose(map.map("pose")); }

std::optional<Corrosion> read_corrosion(const core::YamlMap& map) {
  if (!map.has("corrosion")) return std::nullopt;
  const core::YamlMap c = map.map("corrosion");
  Corrosion out;
  out.seed = c.get<std::uint64_t>("seed");
  out.coverage = c.get<double>("coverage");
  out.scale = c.get_or<double>("scale", out.scale);
  c.finish();
  return out;
}

Member read_member(const core::YamlMap& m) {
  Member out;
  out.name = m.get<std::string>("name");
  out.pose = read_member_pose(m);
  out.face.outline = m.get<core::Polygon2>("outline");
  out.face.holes = m.get_or<std::vector<core::Polygon2>>("holes", {});
  out.thickness = m.get<double>("thickness");
  out.corrosion = read_corrosion(m);
  m.finish();
  return out;
}

std::vector<core::Polygon2> read_bolt_holes(const core::YamlMap& s) {
  std::vector<core::Polygon2> holes;
  for (const core::YamlMap& b : s.maps("bolt_holes")) {
    auto pattern = bolt_pattern(b.get<Eigen::Vector2d>("centre"), b.get<int>("rows"), b.get<int>("cols"),
                                b.get<double>("pitch"), b.get<double>("diameter"));
    b.finish();
    holes.insert(holes.end(), pattern.begin(), pattern.end());
  }
  return holes;
}

std::vector<Member> read_shape(const core::YamlMap& s) {
  const std::string type = s.get<std::string>("type");
  const std::string name = s.get<std::string>("name");
  const Eigen::Isometry3d pose = read_member_pose(s);
  const auto corrosion = read_corrosion(s);
  std::vector<Member> out;
  if (type == "plate") {
    const Eigen::Vector2d size = s.get<Eigen::Vector2d>("size");
    auto holes = s.get_or<std::vector<core::Polygon2>>("holes", {});
    const auto bolts = read_bolt_holes(s);
    holes.insert(holes.end(), bolts.begin(), bolts.end());
    out.push_back(plate(name, pose, size.x(), size.y(), s.get<double>("thickness"), holes, corrosion));
  } else if (type == "i_girder") {
    IGirder g;
    g.length = s.get<double>("length");
    g.flange_width = s.get<double>("flange_width");
    g.depth = s.get<double>("depth");
    g.flange_thickness = s.get<double>("flange_thickness");
    g.web_thickness = s.get<double>("web_thickness");
    if (!(g.depth > 2 * g.flange_thickness))
      throw InputError(fmt::format("{}: depth {} must exceed twice the flange thickness {}", s.where("depth"), g.depth,
                                   g.flange_thickness));
    out = i_girder(name, pose, g, corrosion);
  } else if (type == "l_angle") {
    out = l_angle(name, pose, s.get<double>("length"), s.get<double>("leg_a"), s.get<double>("leg_b"),
                  s.get<double>("thickness"), corrosion);
  } else if (type == "stiffener") {
    out.push_back(stiffener(name, pose, s.get<double>("height"), s.get<double>("width"), s.get<double>("thickness")));
  } else {
    throw InputError(
        fmt::format("{}: unknown shape type '{}' (plate, i_girder, l_angle, stiffener)", s.where("type"), type));
  }
  s.finish();
  return out;
}

Marker read_marker(const core::YamlMap& m) {
  Marker k;
  k.id = m.get<int>("id");
  k.dictionary = m.get_or<std::string>("dictionary", k.dictionary);
  k.member = m.get<std::string>("member");
  k.xy = m.get<Eigen::Vector2d>("xy");
  k.size = m.get<double>("size");
  k.yaw = m.get_or<double>("yaw", 0.0);
  m.finish();
  return k;
}

View read_view(const core::YamlMap& m) {
  View v;
  v.name = m.get<std::string>("name");
  if (m.has("pose")) {
    v.T_world_camera = read_member_pose(m);
    m.finish();
  } else {
    v.T_world_camera = core::read_pose(m);  // inline eye, target, up (finishes the map)
  }
  return v;
}

}  // namespace

World parse_world(const std::string& yaml_text, const std::string& source_name) {
  const core::YamlMap root = core::YamlMap::parse(yaml_text, source_name);
  World world;
  for (const auto& m : root.maps("members")) world.members.push_back(read_member(m));
  for (const auto& s : root.maps("shapes")) {
    auto members = read_shape(s);
    world.members.insert(world.members.end(), members.begin(), members.end());
  }
  for (const auto& k : root.maps("markers")) world.markers.push_back(read_marker(k));
  for (const auto& v : root.maps("views")) world.views.push_back(read_view(v));
  root.finish();
  if (world.members.empty()) throw InputError(fmt::format("{}: the world has no members (members: or shapes:)", source_name));
  try {
    validate(world);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", source_name, e.what()));
  }
  return world;
}

World load_world(const std::string& path) {
  return parse_world(core::read_text_file(path), path);
}

}  // namespace ara::world
