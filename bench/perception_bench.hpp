#pragma once
// Speed of the switching perception against the PCL-standard pipeline on the same frames.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ara/perception/switching.hpp"

namespace ara::bench {

struct PerceptionBenchOptions {
  std::uint64_t seed = 1;
  int repeats = 5;          // timed runs per frame (the median is taken over all runs)
  int frames = 12;          // frames taken from the scene suite
  std::string robot_yaml;   // robot facts: the camera mount (config/robot.yaml)
  perception::SwitchingParams params;
};

/// Runs PCL's PassThrough + VoxelGrid + SACSegmentation (RANSAC planes, extracted one after the
/// other as ours does; its filters built once, its clouds reused) and our filter + planes, then our
/// whole decision, on the same pixels of the same 640 x 480 frames in this process, one thread (set
/// in OpenCV and OpenMP and read back from them): every pixel (pixel_stride 1, the headline) and
/// every second pixel of every second row (2). Returns {"rows": [{"pixel_stride", "ours_ms",
/// "pcl_ms", "ratio", "ours_total_ms", ...}, ...], "threads": {"opencv", "openmp"}, ...}.
nlohmann::json bench_perception(const PerceptionBenchOptions& options);

}  // namespace ara::bench
