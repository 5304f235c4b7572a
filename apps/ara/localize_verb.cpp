// ara localize: the robot base's pose in the world from ArUco markers in a colour image;
// ara eval localization: accuracy over seeded rendered views.
#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/localization/marker_localizer.hpp"
#include "cli.hpp"
#include "localization_eval.hpp"

namespace ara::app {

void add_localize_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct Args {
    std::string image, map, camera_info;
    std::vector<double> intrinsics, extrinsics;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("localize", "base pose in the world from ArUco markers on the standing surface");
  cmd->add_option("image", a->image, "colour image (PNG/JPEG)")->required();
  CLI::Option* intrinsics = cmd->add_option("--intrinsics", a->intrinsics, "fx fy cx cy (px) of an ideal pinhole camera")->expected(4)->type_name("FX FY CX CY");
  CLI::Option* info = cmd->add_option("--camera-info", a->camera_info, "the camera's calibration with its distortion: a ROS camera_info YAML or an OpenCV calibration YAML")
                          ->check(CLI::ExistingFile);
  intrinsics->excludes(info);
  info->excludes(intrinsics);
  cmd->add_option("--map", a->map, "marker map (YAML)")->required();
  add_pose_option(*cmd, "--extrinsics", a->extrinsics, "T_base_camera of the optical frame")->required();
  cmd->callback([a, &out, &run] {
    run = [a, &out] {
      if (a->intrinsics.empty() == a->camera_info.empty()) throw core::InputError("localize: give --intrinsics or --camera-info");
      const core::RgbImage image = core::read_rgb(a->image);
      localization::CameraCalibration camera;
      if (!a->camera_info.empty()) {
        camera = localization::load_camera_calibration(a->camera_info);
      } else {
        core::CameraIntrinsics& K = camera.intrinsics;
        K.width = image.width, K.height = image.height;
        K.fx = a->intrinsics[0], K.fy = a->intrinsics[1], K.cx = a->intrinsics[2], K.cy = a->intrinsics[3];
        try {
          K.validate();
        } catch (const core::ParameterError& e) {
          throw core::InputError(fmt::format("--intrinsics: {}", e.what()));
        }
      }
      if (camera.intrinsics.width != image.width || camera.intrinsics.height != image.height)
        throw core::InputError(fmt::format("localize: {} is {}x{} but {} calibrates a {}x{} camera", a->image, image.width, image.height,
                                           a->camera_info, camera.intrinsics.width, camera.intrinsics.height));
      const localization::MarkerMap map = localization::load_marker_map(a->map);
      const localization::Localization loc = localization::localize(image, camera, map, core::pose_from_7(a->extrinsics), config().localization);
      nlohmann::json markers = nlohmann::json::array();
      std::string human = fmt::format("{}\n", localization::to_string(loc.status));
      for (const auto& m : loc.markers) {
        nlohmann::json j = {{"id", m.id}, {"dictionary", m.dictionary}, {"used", m.used}};
        if (m.used || m.reprojection_px > 0) j["reprojection_px"] = m.reprojection_px;
        if (!m.used) j["rejected"] = m.rejected;
        markers.push_back(j);
        human += fmt::format("  marker {} ({}): {}\n", m.id, m.dictionary, m.used ? fmt::format("used, {:.2f} px", m.reprojection_px) : m.rejected);
      }
      nlohmann::json result = {{"status", localization::to_string(loc.status)}, {"markers", markers}};
      if (loc.status == localization::LocalizationStatus::ok) {
        const auto v = core::to_7(loc.T_world_base);
        result["base_pose"] = {{"position", {v[0], v[1], v[2]}}, {"orientation_xyzw", {v[3], v[4], v[5], v[6]}}};
        result["reprojection_px"] = loc.reprojection_px;
        human += "  base " + core::format_pose(loc.T_world_base);
      } else {
        result["base_pose"] = nullptr;
        result["reason"] = loc.reason;
        human += "  " + loc.reason;
      }
      out.emit(result, human);
    };
  });

  auto e = std::make_shared<bench::LocalizationEvalOptions>();
  CLI::App* eval = app.get_subcommand("eval");
  CLI::App* el = eval->add_subcommand("localization", "ArUco localization over seeded rendered views");
  el->add_option("--views", e->views, "clean views (plus a third as many cut off, and occluded)")->capture_default_str()->check(CLI::Range(1, 100000));
  el->add_option("--seed", e->seed, "view seed")->capture_default_str();
  el->callback([e, &out, &run] {
    run = [e, &out] {
      bench::LocalizationEvalOptions options = *e;
      options.localizer = config().localization;
      const nlohmann::json r = bench::evaluate_localization(options);
      std::string human = fmt::format("localization, seed {}:\n", e->seed);
      for (const auto& b : r["distance_bins"])
        human += fmt::format("  {:.2f}-{:.2f} m: {}/{} poses, position median {:.2f} mm p95 {:.2f} mm, yaw median {:.3f} deg p95 {:.3f} deg\n",
                             b["distance_m"][0].get<double>(), b["distance_m"][1].get<double>(), b["poses"].get<int>(),
                             b["views"].get<int>(), b["position_mm"]["median"].get<double>(), b["position_mm"]["p95"].get<double>(),
                             b["yaw_deg"]["median"].get<double>(), b["yaw_deg"]["p95"].get<double>());
      human += fmt::format("  cut off: {} poses from {} views; occluded: {} poses from {} views (position p95 {:.2f} mm)",
                           r["cut_off"]["poses"].get<int>(), r["cut_off"]["views"].get<int>(), r["occluded"]["poses"].get<int>(),
                           r["occluded"]["views"].get<int>(), r["occluded"]["position_mm"]["p95"].get<double>());
      out.emit(r, human);
    };
  });
}

}  // namespace ara::app
