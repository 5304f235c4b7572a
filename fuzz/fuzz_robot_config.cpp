// Robot facts (config/robot.yaml, ara perceive --robot): the camera mount.
#include "ara/world/scenes.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] {
    const Eigen::Isometry3d mount = ara::world::parse_camera_mount(ara::fuzz::text_of(data, size), "fuzz.yaml");
    ara::fuzz::require(mount.matrix().allFinite(), "an accepted camera mount is finite");
  });
  return 0;
}
