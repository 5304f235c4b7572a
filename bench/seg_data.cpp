#include "seg_data.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/core/region_raster.hpp"
#include "ara/inspection/defect_map.hpp"
#include "ara/inspection/metrics.hpp"
#include "ara/world/builders.hpp"
#include "ara/world/corrosion.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "render_bench.hpp"

namespace ara::bench {
namespace {
constexpr double kPi = std::numbers::pi;

world::CameraModel inspection_camera() {
  world::CameraModel m;
  m.intrinsics = inspection_intrinsics();
  m.noise.enabled = false;  // only the colour image is used
  return m;
}

inspection::Mask defect_mask(const world::RgbdFrame& f, int width, int height) {
  inspection::Mask m(width, height);
  for (std::size_t i = 0; i < m.data.size(); ++i) m.data[i] = (f.label[i] & world::kDefectBit) ? 255 : 0;
  return m;
}

// Lighting: gain, white balance, gamma and a head-lamp fall-off towards the image corners.
void relight(core::RgbImage& im, std::mt19937_64& rng) {
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const double gain = u(0.55, 1.35), gamma = u(0.8, 1.25), falloff = u(0.0, 0.45);
  const double wb[3] = {u(0.9, 1.1), u(0.95, 1.05), u(0.9, 1.1)};
  const double cu = u(0.3, 0.7) * im.width, cv = u(0.3, 0.7) * im.height, r2 = 0.25 * (im.width * im.width + im.height * im.height);
  for (int v = 0; v < im.height; ++v)
    for (int x = 0; x < im.width; ++x) {
      const double lamp = 1.0 - falloff * ((x - cu) * (x - cu) + (v - cv) * (v - cv)) / r2;
      std::uint8_t* px = im.px(x, v);
      for (int c = 0; c < 3; ++c)
        px[c] = static_cast<std::uint8_t>(std::clamp(255.0 * std::pow(px[c] / 255.0, gamma) * gain * wb[c] * lamp, 0.0, 255.0));
    }
}

std::optional<world::Corrosion> random_corrosion(std::mt19937_64& rng, double healthy_probability) {
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  if (u(0, 1) < healthy_probability) return std::nullopt;
  return world::Corrosion{rng(), u(0.05, 0.5), u(0.02, 0.08)};
}
}  // namespace

core::CameraIntrinsics inspection_intrinsics() {
  core::CameraIntrinsics K;
  K.width = 320;
  K.height = 240;
  K.fx = K.fy = 570.3 / 2;
  K.cx = 159.5;
  K.cy = 119.5;
  return K;
}

inspection::SegSample render_seg_sample(std::mt19937_64& rng, const std::string& name, SegAppearance appearance) {
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  world::World w;
  std::vector<core::Polygon2> holes;
  if (u(0, 1) < 0.3) holes = world::bolt_pattern({u(-0.1, 0.1), u(-0.1, 0.1)}, 2 + static_cast<int>(u(0, 3)), 2 + static_cast<int>(u(0, 3)), u(0.06, 0.1), u(0.018, 0.026));
  w.members.push_back(world::plate("plate", Eigen::AngleAxisd(u(-kPi, kPi), Eigen::Vector3d::UnitZ()) * Eigen::Isometry3d::Identity(), 3.0, 3.0, 0.012,
                                   holes, random_corrosion(rng, 0.08)));
  if (holes.empty() && u(0, 1) < 0.35)  // an ArUco decal (the robot localizes with them): not corrosion
    w.markers.push_back(world::Marker{static_cast<int>(u(0, 50)), "DICT_4X4_50", "plate", {u(-0.15, 0.15), u(-0.15, 0.15)}, u(0.05, 0.1), u(-kPi, kPi)});
  if (u(0, 1) < 0.4) {
    // A second member across the view: a plate standing on the first (a web or a wall).
    const double a = u(-kPi, kPi), off = u(0.05, 0.35);
    const Eigen::Isometry3d T = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(off, 0, 0.4) *
                                Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY());
    w.members.push_back(world::plate("wall", T, 0.8, 3.0, 0.012, {}, random_corrosion(rng, 0.3)));
  }
  const world::RgbdCamera camera(w, inspection_camera());
  // The camera: 0.3-0.9 m from a point near the origin, up to 55 deg off the normal, any roll.
  const double d = u(0.3, 0.9), tilt = u(0, 55) * kPi / 180, az = u(-kPi, kPi);
  const Eigen::Vector3d target(u(-0.1, 0.1), u(-0.1, 0.1), 0);
  const Eigen::Vector3d eye = target + d * Eigen::Vector3d(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt));
  const double roll = u(-kPi, kPi);
  const Eigen::Isometry3d T_world_camera = core::look_at(eye, target, Eigen::Vector3d(std::cos(roll), std::sin(roll), 0.3));
  const std::uint64_t frame_seed = rng();
  const world::RgbdFrame f = camera.render(T_world_camera, frame_seed);
  inspection::SegSample s;
  s.name = name;
  s.image = f.rgb;
  if (appearance != SegAppearance::rendered) {
    // The decals' pixels: where the view without them differs.
    std::vector<std::uint8_t> decal(f.label.size(), 0);
    if (!w.markers.empty()) {
      world::World bare = w;
      bare.markers.clear();
      const world::RgbdFrame g = world::RgbdCamera(bare, inspection_camera()).render(T_world_camera, frame_seed);
      for (std::size_t i = 0; i < decal.size(); ++i)
        decal[i] = !std::equal(f.rgb.data.begin() + 3 * i, f.rgb.data.begin() + 3 * i + 3, g.rgb.data.begin() + 3 * i);
    }
    repaint(s.image, f.label, decal, appearance == SegAppearance::randomised ? training_style() : held_out_style(), rng);
  }
  relight(s.image, rng);
  s.mask = defect_mask(f, f.rgb.width, f.rgb.height);
  return s;
}

nlohmann::json generate_seg_dataset(const std::string& dir, const SegDataOptions& o) {
  if (o.count < 1) throw core::InputError(fmt::format("make-seg-data: --count must be at least 1, got {}", o.count));
  std::mt19937_64 rng(o.seed);
  double defect = 0;
  for (int i = 0; i < o.count; ++i) {
    const inspection::SegSample s = render_seg_sample(rng, fmt::format("s{}_{:05d}", o.seed, i), o.appearance);
    defect += static_cast<double>(std::count(s.mask.data.begin(), s.mask.data.end(), 255)) / static_cast<double>(s.mask.data.size());
    inspection::write_seg_sample(dir, s);
  }
  return {{"images", o.count}, {"defect_fraction", defect / o.count}, {"seed", o.seed}, {"appearance", to_string(o.appearance)}, {"dir", dir}};
}

nlohmann::json bench_segment(const SegBenchOptions& o) {
  if (o.frames < 1) throw core::InputError(fmt::format("bench segment: --frames must be at least 1, got {}", o.frames));
  const int threads = inspection::set_inference_threads(o.threads);
  const inspection::Segmenter model = o.model.empty() ? inspection::Segmenter(inspection::SegNetConfig{}) : inspection::Segmenter::load(o.model);
  std::mt19937_64 rng(1);
  const inspection::SegSample s = render_seg_sample(rng, "bench");
  for (int i = 0; i < 2; ++i) model.segment(s.image);  // warm-up
  std::vector<double> ms;
  for (int i = 0; i < o.frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    model.segment(s.image);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2];
  return {{"median_ms", median},
          {"images_per_s", 1000.0 / median},
          {"min_ms", ms.front()},
          {"threads", threads},
          {"width", s.image.width},
          {"height", s.image.height},
          {"frames", o.frames},
          {"parameters", model.parameter_count()},
          {"model", o.model.empty() ? "untrained (default widths)" : o.model},
          {"cpu", cpu_model()}};
}

nlohmann::json defect_maps(const world::World& w, const inspection::Segmenter& model, const DefectMapOptions& o) {
  const world::RgbdCamera camera(w, inspection_camera());
  const core::CameraIntrinsics K = inspection_intrinsics();
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  nlohmann::json members = nlohmann::json::array();
  std::uint64_t frame_seed = o.seed;
  for (std::size_t mi = 0; mi < w.members.size(); ++mi) {
    const world::Member& m = w.members[mi];
    const core::RegionRaster raster(m.face, world::kFaceTexel);
    const world::FaceTexture truth(raster, m.corrosion, 0);
    inspection::SurfaceGrid g;
    g.T_world_surface = m.pose;
    g.cell = o.cell;
    g.origin = raster.origin();
    g.cols = static_cast<int>(std::ceil(raster.cols() * raster.resolution() / o.cell));
    g.rows = static_cast<int>(std::ceil(raster.rows() * raster.resolution() / o.cell));
    inspection::DefectMap map(g);
    // Views along the normal at `distance`, a lawnmower over the face's bounding box.
    auto stops = [](double extent, double footprint, double step) {
      std::vector<double> at;
      if (extent <= footprint) return std::vector<double>{extent / 2};
      const int n = static_cast<int>(std::ceil((extent - footprint) / step)) + 1;
      for (int k = 0; k < n; ++k) at.push_back(footprint / 2 + (extent - footprint) * k / (n - 1));
      return at;
    };
    const double foot_w = o.distance * K.width / K.fx, foot_h = o.distance * K.height / K.fy;
    int views = 0;
    for (double y : stops(g.rows * g.cell, foot_h, foot_h * (1 - o.overlap)))
      for (double x : stops(g.cols * g.cell, foot_w, foot_w * (1 - o.overlap))) {
        const Eigen::Vector2d c = g.origin + Eigen::Vector2d(x, y);
        const Eigen::Isometry3d T_world_camera = core::look_at(m.pose * Eigen::Vector3d(c.x(), c.y(), o.distance),
                                                               m.pose * Eigen::Vector3d(c.x(), c.y(), 0), m.pose.linear().col(1));
        const world::RgbdFrame f = camera.render(T_world_camera, frame_seed++);
        inspection::Mask on(K.width, K.height);
        for (std::size_t i = 0; i < on.data.size(); ++i) on.data[i] = (f.label[i] & 0x7FFF) == mi + 1 ? 255 : 0;
        map.add(o.oracle ? defect_mask(f, K.width, K.height) : model.segment(f.rgb), K, T_world_camera, &on);
        ++views;
      }
    // Against the truth on the seen cells on the face; steel under an ArUco decal is not visible
    // (the decal with its quiet zone spans at most 0.67 of its marker size each side of its centre).
    auto under_decal = [&](const Eigen::Vector2d& xy) {
      for (const world::Marker& mk : w.markers)
        if (mk.member == m.name && (Eigen::Rotation2Dd(-mk.yaw) * (xy - mk.xy)).cwiseAbs().maxCoeff() < 0.7 * mk.size) return true;
      return false;
    };
    const std::vector<std::int8_t> cells = map.cells();
    inspection::SegCounts counts;
    std::size_t on_face = 0, seen = 0, seen_rust = 0;
    std::vector<std::int8_t> truth_cells(cells.size());
    const int n = std::max(1, static_cast<int>(std::lround(g.cell / world::kFaceTexel)));  // texels per cell side
    for (int r = 0; r < g.rows; ++r)
      for (int col = 0; col < g.cols; ++col) {
        const std::size_t i = static_cast<std::size_t>(r) * g.cols + col;
        // The truth of a cell: the majority of the texture's texels in it (sampled at their centres);
        // a tie is not scored (with cells of two texels, their centres sit on texel corners).
        const Eigen::Vector2d xy = g.centre(col, r);
        int in = 0, rust = 0;
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b) {
            const Eigen::Vector2d t = g.origin + g.cell * Eigen::Vector2d(col + (a + 0.5) / n, r + (b + 0.5) / n);
            in += raster.contains(t), rust += raster.contains(t) && truth.defect_at(t);
          }
        const bool face = raster.contains(xy) && !under_decal(xy), defect = 2 * rust > in;
        truth_cells[i] = defect ? 1 : face ? 0 : -1;
        if (!face) continue;
        ++on_face;
        if (cells[i] < 0) continue;
        ++seen;
        if (2 * rust == in) continue;
        counts.add(cells[i] == 1, defect);
        seen_rust += defect;
      }
    const std::size_t scored = counts.tp + counts.fp + counts.fn + counts.tn;
    const double estimated = scored ? static_cast<double>(counts.tp + counts.fp) / scored : 0.0;  // on the scored cells
    if (!o.out_dir.empty()) {
      const std::string stem = (std::filesystem::path(o.out_dir) / m.name).string();
      std::filesystem::create_directories(std::filesystem::path(stem).parent_path());
      core::write_png(stem + "_map.png", map.image());
      core::write_png(stem + "_truth.png", inspection::cells_image(g.cols, g.rows, truth_cells));
    }
    members.push_back({{"member", m.name},
                       {"views", views},
                       {"seen_fraction", on_face ? static_cast<double>(seen) / on_face : 0.0},
                       {"iou", scored ? nlohmann::json(counts.iou()) : nlohmann::json()},  // null: nothing seen
                       {"accuracy", scored ? nlohmann::json(static_cast<double>(counts.tp + counts.tn) / scored) : nlohmann::json()},
                       {"estimated_fraction", estimated},
                       {"true_fraction_seen", scored ? static_cast<double>(seen_rust) / scored : 0.0},
                       {"true_fraction", truth.corroded_fraction()}});
  }
  return {{"members", members}, {"cell_m", o.cell}, {"distance_m", o.distance}};
}

}  // namespace ara::bench
