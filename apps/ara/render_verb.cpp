// ara render: a frame of the simulated RGB-D camera written as PCD (+ colour and label PNGs).
#include <chrono>

#include <fmt/format.h>

#include "ara/core/cloud_io.hpp"
#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "cli.hpp"

namespace ara::app {
namespace {
struct RenderArgs {
  std::string world;
  std::vector<double> camera;
  std::string view;
  std::string out;
  std::string rgb;
  std::string labels;
  std::string format = "binary";
  std::uint64_t seed = 1;
};

core::PcdFormat parse_format(const std::string& f) {
  if (f == "ascii") return core::PcdFormat::ascii;
  if (f == "binary") return core::PcdFormat::binary;
  if (f == "binary_compressed") return core::PcdFormat::binary_compressed;
  throw core::InputError(fmt::format("--format: '{}' is not ascii, binary or binary_compressed", f));
}
}  // namespace

void add_render_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "render an RGB-D frame of a world from a camera pose");
  cmd->add_option("--world", args->world, "world file (YAML)")->required();
  auto* cam = add_pose_option(*cmd, "--camera", args->camera, "T_world_camera of the optical frame");
  auto* view = cmd->add_option("--view", args->view, "a view named in the world file, instead of --camera");
  cam->excludes(view);
  cmd->add_option("--out", args->out, "output point cloud (PCD)")->required();
  cmd->add_option("--rgb", args->rgb, "output colour image (PNG)");
  cmd->add_option("--labels", args->labels, "output ground-truth labels (16-bit PNG: member index + 1, bit 15 = corroded)");
  cmd->add_option("--format", args->format, "PCD encoding: ascii, binary, binary_compressed")->capture_default_str();
  cmd->add_option("--seed", args->seed, "noise seed")->capture_default_str();
  cmd->callback([args, &out, &run] {
    run = [args, &out] {
      const auto format = parse_format(args->format);
      world::World w = world::load_world(args->world);
      const Eigen::Isometry3d T_world_camera = camera_pose(w, args->camera, args->view, "render");
      const world::CameraModel& model = config().camera;
      const world::RgbdCamera camera(std::move(w), model);
      const auto t0 = std::chrono::steady_clock::now();
      const world::RgbdFrame frame = camera.render(T_world_camera, args->seed);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      core::write_pcd(args->out, frame.cloud, format);
      if (!args->rgb.empty()) core::write_png(args->rgb, frame.rgb);
      if (!args->labels.empty()) core::write_png(args->labels, frame.labels());
      std::vector<int> hits(camera.world().members.size(), 0);
      std::size_t corroded = 0;
      for (const auto l : frame.label) {
        if (l & ~world::kDefectBit) ++hits[(l & ~world::kDefectBit) - 1];
        corroded += (l & world::kDefectBit) ? 1 : 0;
      }
      nlohmann::json members = nlohmann::json::array();
      for (std::size_t i = 0; i < hits.size(); ++i)
        if (hits[i] > 0) members.push_back({{"name", camera.world().members[i].name}, {"pixels", hits[i]}});
      const std::size_t valid = frame.cloud.finite_count();
      const nlohmann::json result = {{"cloud", args->out},
                                     {"width", frame.cloud.width},
                                     {"height", frame.cloud.height},
                                     {"valid_points", valid},
                                     {"corroded_pixels", corroded},
                                     {"members_seen", members},
                                     {"camera_pose", pose_json(T_world_camera)},
                                     {"seed", args->seed},
                                     {"render_ms", ms}};
      out.emit(result, fmt::format("rendered {}x{} frame: {} valid points, {} members seen, {:.1f} ms -> {}",
                                   frame.cloud.width, frame.cloud.height, valid, members.size(), ms, args->out));
    };
  });
}

}  // namespace ara::app
