// Camera config files (config/camera.yaml, ara render --config).
#include "ara/world/rgbd_camera.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] { ara::world::CameraModel::parse(ara::fuzz::text_of(data, size), "fuzz.yaml"); });
  return 0;
}
