#include "seg_appearance.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ara/core/error.hpp"
#include "ara/world/corrosion.hpp"
#include "ara/world/rgbd_camera.hpp"

namespace ara::bench {
namespace {

double luminance(const double* c) { return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]; }

// Three octaves of value noise in [0, 1] at pixel (x, y), coarsest at `scale` px.
double fbm(int x, int y, double scale, std::uint64_t seed) {
  const Eigen::Vector2d p(x, y);
  return 0.5 * world::value_noise(p, scale, seed) + 0.3 * world::value_noise(p, scale / 2, seed + 1) +
         0.2 * world::value_noise(p, scale / 4, seed + 2);
}

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

}  // namespace

const char* to_string(SegAppearance a) {
  switch (a) {
    case SegAppearance::rendered: return "rendered";
    case SegAppearance::randomised: return "randomised";
    case SegAppearance::held_out: return "held_out";
  }
  return "?";
}

SegAppearance seg_appearance_from(const std::string& word) {
  for (const SegAppearance a : {SegAppearance::rendered, SegAppearance::randomised, SegAppearance::held_out})
    if (word == to_string(a)) return a;
  throw core::InputError(fmt::format("appearance '{}' is none of rendered, randomised, held_out", word));
}

AppearanceStyle training_style() {
  AppearanceStyle s;
  s.rust = {{196, 98, 38}, {165, 80, 35}, {120, 62, 30}, {80, 45, 25}, {60, 38, 25}, {140, 52, 35}};
  // Greys, a green and a blue grey, white, and a red-oxide primer: the hard case, paint as red as rust.
  s.paint = {{118, 124, 130}, {170, 172, 175}, {75, 78, 82}, {105, 125, 110}, {90, 110, 140}, {220, 220, 215}, {165, 85, 70}};
  s.colour_jitter = 10;
  s.p_shadow = 0.5;
  return s;
}

AppearanceStyle held_out_style() {
  AppearanceStyle s;
  s.rust = {{185, 135, 65}, {100, 80, 60}, {55, 40, 60}, {215, 125, 60}};  // ochre, umber, a purple black, light orange
  s.paint = {{70, 110, 80}, {120, 160, 190}, {195, 180, 140}, {40, 42, 45}, {215, 200, 120}};  // bridge green, sky blue, beige, black, yellow
  s.rust_scale_px = {2, 50};
  s.p_pits = 0.7;
  s.pit_density = {0.05, 0.2};
  s.p_flakes = 0.5;
  s.flake_density = {0.05, 0.15};
  s.paint_texture = {0.05, 0.3};
  s.p_streaks = 0.6;
  s.streak_alpha = {0.2, 0.5};
  s.streak_length_px = {20, 100};
  s.p_shadow = 0.6;
  s.shadow_depth = {0.2, 0.6};
  s.shadow_soft_px = {1, 10};
  s.p_specular = 0.5;
  s.specular_gain = {100, 255};
  s.p_blur = 0.7;
  s.blur_sigma_px = {0.8, 2.2};
  s.p_noise = 0.9;
  s.noise_sigma = {4, 12};
  s.p_jpeg = 0.8;
  s.jpeg_quality = {20, 60};
  return s;
}

AppearanceStyle no_effects() {
  AppearanceStyle s = training_style();
  s.p_rust = s.p_pits = s.p_flakes = s.p_paint = s.p_streaks = s.p_background = s.p_shadow = s.p_specular = s.p_blur = s.p_noise = s.p_jpeg = 0.0;
  return s;
}

void repaint(core::RgbImage& image, const std::vector<std::uint16_t>& label, const std::vector<std::uint8_t>& decal, const AppearanceStyle& s,
             std::mt19937_64& rng) {
  const int W = image.width, H = image.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  if (label.size() != n || decal.size() != n || image.data.size() != 3 * n)
    throw core::InputError(fmt::format("repaint: image {}x{} with {} labels and {} decal flags", W, H, label.size(), decal.size()));
  if (s.rust.empty() || s.paint.empty()) throw core::InputError("repaint: a style needs at least one rust and one paint colour");
  auto u = [&](Range r) { return std::uniform_real_distribution<double>(r.lo, r.hi)(rng); };
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  auto pick = [&](const std::vector<Eigen::Vector3d>& v) {
    Eigen::Vector3d c = v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
    for (int k = 0; k < 3; ++k) c[k] += u({-s.colour_jitter, s.colour_jitter});
    return c;
  };

  // Every draw first, in a fixed order: the same rng gives the same image.
  const bool rust = chance(s.p_rust);
  const Eigen::Vector3d rust_a = pick(s.rust), rust_b = pick(s.rust);
  const double rust_scale = u(s.rust_scale_px);
  const bool pits = chance(s.p_pits), flakes = chance(s.p_flakes), paint = chance(s.p_paint), streaks = chance(s.p_streaks);
  const double pit_density = u(s.pit_density), flake_density = u(s.flake_density), paint_texture = u(s.paint_texture);
  const double streak_alpha = u(s.streak_alpha), streak_length = u(s.streak_length_px), streak_angle = u({-std::numbers::pi, std::numbers::pi});
  const bool background = chance(s.p_background);
  const Eigen::Vector3d bg_a(u({0, 255}), u({0, 255}), u({0, 255})), bg_b(u({0, 255}), u({0, 255}), u({0, 255}));
  const double bg_angle = u({-std::numbers::pi, std::numbers::pi});
  // Shadows: a half-plane (a member or the robot between the lamp and the steel), or up to two more
  // bands (a railing, a stiffener), each with a soft edge.
  struct Shadow {
    double depth, nx, ny, at, soft, band;  // band: its width in px, 0 for a half-plane
  };
  std::vector<Shadow> shadows;
  if (chance(s.p_shadow)) {
    const int count = 1 + static_cast<int>(u({0, 2.999}));
    for (int k = 0; k < count; ++k) {
      const double a = u({-std::numbers::pi, std::numbers::pi});
      shadows.push_back({u(s.shadow_depth), std::cos(a), std::sin(a), u({-0.4, 0.4}) * std::hypot(W, H), u(s.shadow_soft_px),
                         k == 0 ? 0.0 : u({8, 60})});
    }
  }
  const int highlights = chance(s.p_specular) ? 1 + static_cast<int>(u({0, 2.999})) : 0;
  const bool blur = chance(s.p_blur), noise = chance(s.p_noise), jpeg = chance(s.p_jpeg);
  const double blur_sigma = u(s.blur_sigma_px), noise_sigma = u(s.noise_sigma), jpeg_quality = u(s.jpeg_quality);
  const std::uint64_t seed = rng();
  std::map<std::uint16_t, Eigen::Vector3d> paint_of;  // member id -> its paint
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t id = label[i] & 0x7FFF;
    if (id != 0 && !paint_of.count(id)) paint_of[id] = Eigen::Vector3d::Zero();
  }
  for (auto& [id, c] : paint_of) c = pick(s.paint);

  std::vector<double> out(3 * n);
  for (std::size_t i = 0; i < 3 * n; ++i) out[i] = image.data[i];
  const double rust_lum = luminance(world::kRustAlbedo), paint_lum = luminance(world::kPaintAlbedo);
  const Eigen::Vector3d bare_metal(172, 174, 178);
  std::vector<std::size_t> rusty;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * W + x;
      double* px = &out[3 * i];
      const std::uint16_t id = label[i] & 0x7FFF;
      const bool defect = label[i] & world::kDefectBit;
      if (defect && !decal[i]) rusty.push_back(i);
      if (decal[i]) continue;
      Eigen::Vector3d c;
      if (id == 0) {
        if (!background) continue;
        const double t = 0.5 + 0.5 * ((x - 0.5 * W) * std::cos(bg_angle) + (y - 0.5 * H) * std::sin(bg_angle)) / (0.5 * W);
        c = bg_a + (bg_b - bg_a) * std::clamp(t, 0.0, 1.0);
        c *= 0.7 + 0.6 * fbm(x, y, 24, seed + 10);
      } else if (defect) {
        if (!rust) continue;
        const double shade = luminance(px) / rust_lum;
        c = rust_a + (rust_b - rust_a) * smoothstep(1.6 * fbm(x, y, rust_scale, seed + 20) - 0.3);
        if (pits && world::value_noise(Eigen::Vector2d(x, y), 2.5, seed + 30) < pit_density) c *= 0.25;
        if (flakes && world::value_noise(Eigen::Vector2d(x, y), 4.0, seed + 40) < flake_density) c = bare_metal;
        c *= shade;
      } else {
        if (!paint) continue;
        const double shade = luminance(px) / paint_lum;
        c = paint_of[id] * shade * (1 + paint_texture * (2 * fbm(x, y, 8, seed + 50) - 1));
      }
      for (int k = 0; k < 3; ++k) px[k] = c[k];
    }
  // Stains run from rust over the paint in one direction (rain, gravity), fading along their length.
  if (streaks && !rusty.empty()) {
    const double dx = std::cos(streak_angle), dy = std::sin(streak_angle);
    const int count = std::min<int>(300, static_cast<int>(rusty.size() / 50) + 1);
    std::mt19937_64 r(seed + 60);
    for (int k = 0; k < count; ++k) {
      const std::size_t from = rusty[std::uniform_int_distribution<std::size_t>(0, rusty.size() - 1)(r)];
      const double length = streak_length * std::uniform_real_distribution<double>(0.3, 1.0)(r);
      const double* tint = &out[3 * from];  // a rust pixel: the stains never change one
      for (double t = 1; t < length; t += 1) {
        const int x = static_cast<int>(from % W + t * dx), y = static_cast<int>(from / W + t * dy);
        if (x < 0 || y < 0 || x >= W || y >= H) break;
        const std::size_t j = static_cast<std::size_t>(y) * W + x;
        if ((label[j] & 0x7FFF) == 0 || (label[j] & world::kDefectBit) || decal[j]) continue;
        const double a = streak_alpha * (1 - t / length);
        for (int c = 0; c < 3; ++c) out[3 * j + c] = (1 - a) * out[3 * j + c] + a * tint[c];
      }
    }
  }
  // Over the whole view: a cast shadow's soft edge, specular highlights.
  if (!shadows.empty() || highlights > 0) {
    std::vector<Eigen::Vector3d> blobs;  // x, y, sigma
    std::vector<double> gains;
    for (int k = 0; k < highlights; ++k) {
      blobs.emplace_back(u({0, static_cast<double>(W)}), u({0, static_cast<double>(H)}), u(s.specular_sigma_px));
      gains.push_back(u(s.specular_gain));
    }
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        double* px = &out[3 * (static_cast<std::size_t>(y) * W + x)];
        double f = 1.0, add = 0.0;
        for (const Shadow& sh : shadows) {
          const double d = (x - 0.5 * W) * sh.nx + (y - 0.5 * H) * sh.ny - sh.at;  // px beyond its edge
          const double in = sh.band > 0 ? smoothstep(0.5 + (0.5 * sh.band - std::abs(d)) / sh.soft) : smoothstep(0.5 + d / sh.soft);
          f *= 1 - (1 - sh.depth) * in;
        }
        for (std::size_t k = 0; k < blobs.size(); ++k) {
          const double r2 = (x - blobs[k].x()) * (x - blobs[k].x()) + (y - blobs[k].y()) * (y - blobs[k].y());
          add += gains[k] * std::exp(-0.5 * r2 / (blobs[k].z() * blobs[k].z()));
        }
        for (int c = 0; c < 3; ++c) px[c] = px[c] * f + add;
      }
  }
  for (std::size_t i = 0; i < 3 * n; ++i) image.data[i] = static_cast<std::uint8_t>(std::clamp(std::lround(out[i]), 0L, 255L));
  // The camera: blur, sensor noise, JPEG.
  cv::Mat m(H, W, CV_8UC3, image.data.data());
  if (blur) cv::GaussianBlur(m, m, cv::Size(0, 0), blur_sigma);
  if (noise) {
    std::normal_distribution<double> g(0.0, noise_sigma);
    std::mt19937_64 r(seed + 70);
    for (auto& v : image.data) v = static_cast<std::uint8_t>(std::clamp(std::lround(v + g(r)), 0L, 255L));
  }
  if (jpeg) {
    cv::Mat bgr;
    cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> bytes;
    cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, static_cast<int>(std::lround(jpeg_quality))});
    cv::cvtColor(cv::imdecode(bytes, cv::IMREAD_COLOR), m, cv::COLOR_BGR2RGB);
  }
}

}  // namespace ara::bench
