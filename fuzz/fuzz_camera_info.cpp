// Camera calibrations (ara localize --camera-info): ROS camera_info and OpenCV calibration YAML.
#include <cmath>

#include "ara/localization/camera_calibration.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] {
    const ara::localization::CameraCalibration c = ara::localization::parse_camera_calibration(ara::fuzz::text_of(data, size), "fuzz.yaml");
    ara::fuzz::require(c.intrinsics.fx > 0 && c.intrinsics.fy > 0 && std::isfinite(c.intrinsics.cx) && std::isfinite(c.intrinsics.cy),
                       "accepted intrinsics are valid");
    for (double d : c.distortion) ara::fuzz::require(std::isfinite(d), "an accepted distortion coefficient is finite");
  });
  return 0;
}
