// PCD files (ara perceive CLOUD.pcd). PCL's reader takes only a path, so each input goes through a
// file (scripts/fuzz.sh runs each target in a directory of its own).
#include <fstream>

#include <pcl/console/print.h>

#include "ara/core/cloud_io.hpp"
#include "fuzz_input.hpp"

namespace {
// In the working directory, by a fixed name: the path is part of every error message, and libFuzzer
// learns from the bytes the parser compares, so a path of its own per process (a pid, a temporary
// directory) made two runs of the same seed differ.
const std::string input_path = "ara_fuzz_pcd.pcd";
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // PCL's complaints about each bad input
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::ofstream(input_path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  ara::fuzz::parse_or_reject([] {
    const ara::core::Cloud cloud = ara::core::read_pcd(input_path);
    ara::fuzz::require(static_cast<std::size_t>(cloud.width) * cloud.height == cloud.size(), "width x height = points");
  });
  return 0;
}
