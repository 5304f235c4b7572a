#pragma once
// The simulation's speed: real-time factor of the MuJoCo robot (physics, magnets, servos, fall
// detector) alone and with the RGB-D camera rendered at the mission's perception rate, on one core.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace ara::bench {

struct SimBenchOptions {
  int repeats = 3;              // runs of each workload (medians are printed)
  double camera_rate_hz = 2.0;  // the mission's perception rate
  std::uint64_t seed = 1;
  std::string urdf, robot_yaml, two_slabs;  // data files
};

/// {"workloads": [{"name", "sim_time_s", "physics_rtf", "camera_rtf", "frames", "steps_per_s"}], "timestep_s", "cpu", ...}:
/// park-wall 10 s, drive 1 m, and the paper's jump, each physics alone and with the camera.
nlohmann::json bench_sim(const SimBenchOptions& options);

}  // namespace ara::bench
