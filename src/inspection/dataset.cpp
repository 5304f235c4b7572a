#include "ara/inspection/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::inspection {
namespace fs = std::filesystem;

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Stem -> path of the files in `dir` with one of `exts`; a stem twice is an error.
std::map<std::string, fs::path> files_by_stem(const fs::path& dir, std::initializer_list<const char*> exts) {
  if (!fs::is_directory(dir)) throw core::InputError(fmt::format("{}: no such directory", dir.string()));
  std::map<std::string, fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = lower(e.path().extension().string());
    if (std::find_if(exts.begin(), exts.end(), [&](const char* x) { return ext == x; }) == exts.end()) continue;
    const std::string stem = e.path().stem().string();
    if (!out.emplace(stem, e.path()).second)
      throw core::InputError(fmt::format("{}: two files named '{}' ({} and {})", dir.string(), stem, out[stem].filename().string(),
                                         e.path().filename().string()));
  }
  return out;
}

struct Pairs {
  std::map<std::string, fs::path> images, masks;
};

Pairs pairs_of(const std::string& dir) {
  Pairs p{files_by_stem(fs::path(dir) / "images", {".png", ".jpg", ".jpeg"}), files_by_stem(fs::path(dir) / "masks", {".png"})};
  for (const auto& [stem, path] : p.images)
    if (!p.masks.count(stem)) throw core::InputError(fmt::format("{}: image without a mask (expected masks/{}.png)", path.string(), stem));
  for (const auto& [stem, path] : p.masks)
    if (!p.images.count(stem)) throw core::InputError(fmt::format("{}: mask without an image (expected images/{}.png)", path.string(), stem));
  if (p.images.empty()) throw core::InputError(fmt::format("{}: no image/mask pairs in images/ and masks/", dir));
  return p;
}
}  // namespace

std::vector<std::string> list_seg_dataset(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& [stem, path] : pairs_of(dir).images) names.push_back(stem);
  return names;
}

std::vector<SegSample> read_seg_dataset(const std::string& dir) {
  const Pairs p = pairs_of(dir);
  std::vector<SegSample> out;
  for (const auto& [stem, image_path] : p.images) {
    SegSample s;
    s.name = stem;
    s.image = core::read_rgb(image_path.string());
    const core::Mono16Image m = core::read_mono16(p.masks.at(stem).string());
    if (m.width != s.image.width || m.height != s.image.height)
      throw core::InputError(fmt::format("{}: mask is {}x{} but its image is {}x{}", p.masks.at(stem).string(), m.width, m.height,
                                         s.image.width, s.image.height));
    s.mask = Mask(m.width, m.height);
    for (std::size_t i = 0; i < m.data.size(); ++i) s.mask.data[i] = m.data[i] > 0 ? 255 : 0;
    out.push_back(std::move(s));
  }
  return out;
}

void write_mask_png(const std::string& path, const Mask& mask) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, cv::Mat(mask.height, mask.width, CV_8UC1, const_cast<std::uint8_t*>(mask.data.data())));
  } catch (const cv::Exception& e) {
    throw core::InputError(fmt::format("{}: cannot write mask: {}", path, e.what()));
  }
  if (!ok) throw core::InputError(fmt::format("{}: cannot write mask", path));
}

void write_seg_sample(const std::string& dir, const SegSample& s) {
  std::error_code ec;
  for (const char* sub : {"images", "masks"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) throw core::InputError(fmt::format("{}/{}: cannot create directory: {}", dir, sub, ec.message()));
  }
  core::write_png((fs::path(dir) / "images" / (s.name + ".png")).string(), s.image);
  write_mask_png((fs::path(dir) / "masks" / (s.name + ".png")).string(), s.mask);
}

core::RgbImage overlay(const core::RgbImage& image, const Mask& mask) {
  if (mask.width != image.width || mask.height != image.height) throw core::InputError("overlay: mask and image sizes differ");
  core::RgbImage out = image;
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u)
      if (mask.at(u, v)) {
        std::uint8_t* px = out.px(u, v);
        px[0] = static_cast<std::uint8_t>(0.4 * px[0] + 0.6 * 255);
        px[1] = static_cast<std::uint8_t>(0.4 * px[1]);
        px[2] = static_cast<std::uint8_t>(0.4 * px[2] + 0.6 * 255);
      }
  return out;
}

void AugmentParams::validate() const {
  core::require_in_range("augment.crop_width", crop_width, 1, 16384);
  core::require_in_range("augment.crop_height", crop_height, 1, 16384);
  core::require_in_range("augment.gain", gain, 0.0, 0.9);
  core::require_in_range("augment.channel_gain", channel_gain, 0.0, 0.9);
  core::require_in_range("augment.gamma", gamma, 0.0, 0.9);
  core::require_in_range("augment.noise", noise, 0.0, 64.0);
}

SegSample augment(const SegSample& s, const AugmentParams& a, std::mt19937_64& rng) {
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto coin = [&] { return std::uniform_int_distribution<int>(0, 1)(rng) == 1; };
  const int w = std::min(a.crop_width, s.image.width), h = std::min(a.crop_height, s.image.height);
  const int u0 = std::uniform_int_distribution<int>(0, s.image.width - w)(rng);
  const int v0 = std::uniform_int_distribution<int>(0, s.image.height - h)(rng);
  const bool flip_u = a.flips && coin(), flip_v = a.flips && coin();
  const double gain = uniform(1 - a.gain, 1 + a.gain), gamma = uniform(1 - a.gamma, 1 + a.gamma);
  double channel[3];
  for (double& c : channel) c = gain * uniform(1 - a.channel_gain, 1 + a.channel_gain);
  std::normal_distribution<double> noise(0.0, a.noise);
  SegSample out;
  out.name = s.name;
  out.image = core::RgbImage(w, h);
  out.mask = Mask(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int su = u0 + (flip_u ? w - 1 - u : u), sv = v0 + (flip_v ? h - 1 - v : v);
      const std::uint8_t* in = s.image.px(su, sv);
      std::uint8_t* px = out.image.px(u, v);
      for (int c = 0; c < 3; ++c) {
        const double x = 255.0 * std::pow(in[c] / 255.0, gamma) * channel[c] + (a.noise > 0 ? noise(rng) : 0.0);
        px[c] = static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L));
      }
      out.mask.at(u, v) = s.mask.at(su, sv);
    }
  return out;
}

}  // namespace ara::inspection
