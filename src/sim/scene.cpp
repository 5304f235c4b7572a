#include "ara/sim/scene.hpp"

namespace ara::sim {

planning::Mesh mesh_of(const world::Member& m) {
  const world::MemberMesh mm = world::member_mesh(m);
  return {m.name, mm.vertices, mm.triangles};
}

std::vector<planning::Mesh> environment_in(const world::World& world, const Eigen::Isometry3d& T_world_base) {
  const Eigen::Isometry3d T_base_world = T_world_base.inverse();
  std::vector<planning::Mesh> env;
  for (const auto& m : world.members) {
    planning::Mesh mesh = mesh_of(m);
    for (auto& v : mesh.vertices) v = T_base_world * v;
    env.push_back(std::move(mesh));
  }
  return env;
}

std::string standing_member(const world::World& world, const Eigen::Isometry3d& T_world_pose, double tol) {
  for (const auto& m : world.members)
    if (world::on_top_face(m, T_world_pose.translation(), tol)) return m.name;
  return {};
}

}  // namespace ara::sim
