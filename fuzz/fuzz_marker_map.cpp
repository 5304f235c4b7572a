// ArUco marker maps (ara localize --map).
#include "ara/localization/marker_localizer.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] {
    const ara::localization::MarkerMap map = ara::localization::parse_marker_map(ara::fuzz::text_of(data, size), "fuzz.yaml");
    for (const auto& m : map.markers) ara::fuzz::require(m.T_world_marker.matrix().allFinite(), "an accepted marker pose is finite");
  });
  return 0;
}
