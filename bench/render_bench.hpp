#pragma once
// Benchmark of the simulated RGB-D camera: median render time per 640 x 480 frame.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ara/world/world.hpp"

namespace ara::bench {

/// A steel structure of `members` plate members (girders, bolted splice plates, stiffeners) spread
/// in front of the default camera pose, for timing.
world::World bench_world(int members, std::uint64_t seed);

struct RenderBenchOptions {
  int members = 50;
  int frames = 30;
  std::uint64_t seed = 1;
};

/// Renders `frames` frames from a camera sweep over bench_world with the default (realistic) sensor
/// model and, in turn on the same poses, the ideal one, and returns {"median_ms", "mean_ms",
/// "min_ms" (realistic), "ideal_median_ms", "realistic_over_ideal", "frames", "members",
/// "triangles", "threads", "cpu"}.
nlohmann::json bench_render(const RenderBenchOptions& options);

/// The CPU model name from /proc/cpuinfo ("unknown" elsewhere).
std::string cpu_model();

}  // namespace ara::bench
