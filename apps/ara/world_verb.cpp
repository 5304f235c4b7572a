// ara world: what a world file holds (members, markers, views), after validation.
#include <fstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/world/world.hpp"
#include "cli.hpp"

namespace ara::app {

void add_world_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  auto path = std::make_shared<std::string>();
  auto list_views = std::make_shared<bool>(false);
  auto map_out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("world", "validate a world file and describe it");
  cmd->add_option("--world", *path, "world file (YAML)")->required();
  cmd->add_flag("--list-views", *list_views, "print only the view names, one per line, on stdout");
  cmd->add_option("--write-marker-map", *map_out, "write the world's ArUco decals as a marker map (YAML) for ara localize");
  cmd->callback([path, list_views, map_out, &out, &run] {
    run = [path, list_views, map_out, &out] {
      const world::World w = world::load_world(*path);
      if (!map_out->empty()) {
        std::ofstream f(*map_out);
        f << "# Marker map of " << *path << ": each pose is the marker frame in the world (OpenCV's: x right, y up, z out of the face).\nmarkers:\n";
        for (const auto& k : w.markers) {
          const Eigen::Isometry3d T = world::marker_pose(w, k);
          const Eigen::Vector3d rpy = core::rpy_from_rotation(T.linear());
          f << fmt::format("  - {{id: {}, dictionary: {}, size: {}, pose: {{xyz: [{:.9g}, {:.9g}, {:.9g}], rpy: [{:.12g}, {:.12g}, {:.12g}]}}}}\n", k.id,
                           k.dictionary, k.size, T.translation().x(), T.translation().y(), T.translation().z(), rpy.x(), rpy.y(), rpy.z());
        }
        if (!f) throw core::InputError(*map_out + ": cannot write the marker map");
      }
      if (*list_views) {
        for (const auto& v : w.views) fmt::print("{}\n", v.name);
        return;
      }
      nlohmann::json members = nlohmann::json::array(), markers = nlohmann::json::array(), views = nlohmann::json::array();
      std::string human = fmt::format("{}: {} members, {} markers, {} views\n", *path, w.members.size(), w.markers.size(),
                                      w.views.size());
      for (const auto& m : w.members) {
        members.push_back({{"name", m.name},
                           {"area_m2", m.face.area()},
                           {"holes", m.face.holes.size()},
                           {"thickness", m.thickness},
                           {"normal", {m.pose.linear()(0, 2), m.pose.linear()(1, 2), m.pose.linear()(2, 2)}},
                           {"corrosion_coverage", m.corrosion ? m.corrosion->coverage : 0.0}});
        human += fmt::format("  member {:<24} {:.3f} m2, {} holes, {} mm thick\n", m.name, m.face.area(), m.face.holes.size(),
                             m.thickness * 1000);
      }
      for (const auto& k : w.markers) markers.push_back({{"id", k.id}, {"dictionary", k.dictionary}, {"member", k.member}});
      for (const auto& v : w.views) {
        views.push_back(v.name);
        human += fmt::format("  view {:<12} camera {}\n", v.name, core::format_pose(v.T_world_camera));
      }
      out.emit({{"world", *path}, {"members", members}, {"markers", markers}, {"views", views}}, human);
    };
  });
}

}  // namespace ara::app
