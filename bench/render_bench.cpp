#include "render_bench.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "ara/core/pose.hpp"
#include "ara/world/builders.hpp"
#include "ara/world/rgbd_camera.hpp"

namespace ara::bench {

world::World bench_world(int members, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  world::World w;
  // A floor deck with bolt holes under everything, then girders, splice plates and stiffeners.
  w.members.push_back(world::plate("deck", Eigen::Isometry3d::Identity(), 4.0, 3.0, 0.012,
                                   world::bolt_pattern({0.8, 0.0}, 4, 5, 0.06, 0.022),
                                   world::Corrosion{seed, 0.25, 0.04}));
  int k = 0;
  while (static_cast<int>(w.members.size()) < members) {
    const double x = -1.2 + 0.6 * (k % 5) + jitter(rng);
    const double y = -0.9 + 0.6 * ((k / 5) % 4) + jitter(rng);
    const Eigen::Isometry3d pose = core::pose_from_xyz_rpy({x, y, 0.45}, {0, 0, std::numbers::pi / 2 * (k % 2)});
    std::vector<world::Member> shape;
    switch (k % 3) {
      case 0: shape = world::i_girder(fmt::format("girder{}", k), pose, world::IGirder{0.5, 0.2, 0.3, 0.012, 0.008},
                                      world::Corrosion{seed + k, 0.2, 0.03}); break;
      case 1: shape.push_back(world::plate(fmt::format("splice{}", k), pose, 0.4, 0.25, 0.01,
                                    world::bolt_pattern({0, 0}, 2, 4, 0.07, 0.02), world::Corrosion{seed + k, 0.3, 0.03}));
              break;
      default: shape = world::l_angle(fmt::format("angle{}", k), pose, 0.5, 0.1, 0.1, 0.008); break;
    }
    for (auto& m : shape)
      if (static_cast<int>(w.members.size()) < members) w.members.push_back(std::move(m));
    ++k;
  }
  world::validate(w);
  return w;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

nlohmann::json bench_render(const RenderBenchOptions& options) {
  // The default (realistic) sensor model and the ideal one (depth noise only) on the same world and
  // poses, frame by frame in turn, so that a busy machine slows both alike.
  const world::World w = bench_world(options.members, options.seed);
  const world::RgbdCamera camera(w, world::CameraModel{});
  const world::RgbdCamera ideal(w, world::CameraModel::ideal());
  std::vector<double> ms, ideal_ms;
  world::RgbdFrame frame;
  const auto timed = [&](const world::RgbdCamera& c, const Eigen::Isometry3d& pose, std::uint64_t seed) {
    const auto t0 = std::chrono::steady_clock::now();
    c.render(pose, seed, frame);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int i = 0; i < options.frames + 1; ++i) {
    // A sweep over the structure, looking down and forward as the robot's camera does.
    const double a = 2.0 * std::numbers::pi * i / std::max(1, options.frames);
    const Eigen::Isometry3d pose = core::look_at({0.8 * std::cos(a), 0.6 * std::sin(a), 1.6},
                                                 {0.3 * std::cos(a + 1), 0.3 * std::sin(a + 1), 0.2}, {0, 0, 1});
    const double t = timed(camera, pose, options.seed + i), t_ideal = timed(ideal, pose, options.seed + i);
    if (i > 0) ms.push_back(t), ideal_ms.push_back(t_ideal);  // the first frame sizes the buffers
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  double sum = 0;
  for (double t : ms) sum += t;
  const double m = median(ms), m_ideal = median(ideal_ms);
  return {{"median_ms", m},
          {"mean_ms", sum / ms.size()},
          {"min_ms", *std::min_element(ms.begin(), ms.end())},
          {"ideal_median_ms", m_ideal},
          {"realistic_over_ideal", m / m_ideal},
          {"frames", options.frames},
          {"members", camera.world().members.size()},
          {"triangles", camera.triangle_count()},
          {"width", camera.model().intrinsics.width},
          {"height", camera.model().intrinsics.height},
          {"threads", 1},
          {"cpu", cpu_model()},
          {"seed", options.seed}};
}

}  // namespace ara::bench
