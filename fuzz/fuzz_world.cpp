// World files (worlds/*.yaml): parse_world, and the mesh of every member a valid world has.
#include "ara/world/world.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] {
    const ara::world::World world = ara::world::parse_world(ara::fuzz::text_of(data, size), "fuzz.yaml");
    // A validated world must be renderable: its members triangulate into meshes with valid indices.
    for (const auto& member : world.members) {
      const ara::world::MemberMesh mesh = ara::world::member_mesh(member);
      for (const auto& t : mesh.triangles)
        for (const int v : t) ara::fuzz::require(v >= 0 && v < static_cast<int>(mesh.vertices.size()), "mesh index in range");
    }
  });
  return 0;
}
