// The training data's domain randomisation (bench/seg_appearance): each effect on its own changes
// what it should and nothing else, the labels never change, and the held-out style is another
// distribution than the training one.
#include <cmath>

#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "seg_appearance.hpp"
#include "seg_data.hpp"

using namespace ara;
using namespace ara::bench;

namespace {
constexpr int W = 64, H = 48;

// A view with known labels: background in the top rows, rust (member 1) on the left half below,
// paint on the right half, a decal square in the middle; the colours are the renderer's albedos
// shaded by a gradient.
struct View {
  core::RgbImage image{W, H};
  std::vector<std::uint16_t> label = std::vector<std::uint16_t>(W * H, 0);
  std::vector<std::uint8_t> decal = std::vector<std::uint8_t>(W * H, 0);
  View() {
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * W + x;
        std::uint8_t* px = image.px(x, y);
        if (y < 8) continue;  // nothing hit: black
        const double shade = 0.6 + 0.6 * x / W;
        const bool rust = x < W / 2;
        label[i] = static_cast<std::uint16_t>(1 | (rust ? world::kDefectBit : 0));
        for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>(shade * (rust ? world::kRustAlbedo[c] : world::kPaintAlbedo[c]));
        if (x >= 28 && x < 36 && y >= 24 && y < 32) {
          decal[i] = 1;
          for (int c = 0; c < 3; ++c) px[c] = (x + y) % 2 ? 235 : 20;
        }
      }
  }
  bool is(int x, int y, bool rust) const {
    const std::size_t i = static_cast<std::size_t>(y) * W + x;
    return label[i] != 0 && !decal[i] && static_cast<bool>(label[i] & world::kDefectBit) == rust;
  }
};

double channel_distance(const core::RgbImage& a, const core::RgbImage& b, int x, int y) {
  double d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(static_cast<double>(a.px(x, y)[c]) - b.px(x, y)[c]));
  return d;
}
}  // namespace

TEST(Appearance, EachLocalEffectChangesOnlyItsPixels) {
  struct Case {
    const char* name;
    void (*on)(AppearanceStyle&);
    bool rust, paint, background;  // which pixels must change
  };
  const Case cases[] = {
      {"rust", [](AppearanceStyle& s) { s.p_rust = 1; }, true, false, false},
      {"paint", [](AppearanceStyle& s) { s.p_paint = 1; }, false, true, false},
      {"background", [](AppearanceStyle& s) { s.p_background = 1; }, false, false, true},
  };
  for (const Case& k : cases) {
    View v;
    AppearanceStyle s = no_effects();
    k.on(s);
    // One palette colour far from the rendered one, so "changed" is certain.
    s.rust = {{40, 32, 28}};
    s.paint = {{220, 220, 215}};
    const core::RgbImage before = v.image;
    std::mt19937_64 rng(7);
    repaint(v.image, v.label, v.decal, s, rng);
    int rust_changed = 0, paint_changed = 0, bg_changed = 0, decal_changed = 0, rust_n = 0, paint_n = 0, bg_n = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const bool changed = channel_distance(before, v.image, x, y) > 0;
        const std::size_t i = static_cast<std::size_t>(y) * W + x;
        if (v.decal[i]) decal_changed += changed;
        else if (v.label[i] == 0) bg_n++, bg_changed += changed;
        else if (v.is(x, y, true)) rust_n++, rust_changed += changed;
        else paint_n++, paint_changed += changed;
      }
    EXPECT_EQ(decal_changed, 0) << k.name;
    EXPECT_EQ(rust_changed, k.rust ? rust_n : 0) << k.name;
    EXPECT_EQ(paint_changed, k.paint ? paint_n : 0) << k.name;
    EXPECT_GT(bg_changed, k.background ? bg_n * 9 / 10 : -1) << k.name;  // a random colour may be black at a pixel
    if (!k.background) {
      EXPECT_EQ(bg_changed, 0) << k.name;
    }
  }
}

TEST(Appearance, RepaintingKeepsTheShading) {
  // The rendered gradient (0.6 -> 1.2 across the image) survives a new paint: brighter to the right,
  // by the same ratio.
  View v;
  AppearanceStyle s = no_effects();
  s.p_paint = 1;
  s.paint = {{90, 110, 140}};
  s.paint_texture = {0, 0};
  std::mt19937_64 rng(3);
  const core::RgbImage before = v.image;
  repaint(v.image, v.label, v.decal, s, rng);
  const int y = 40, x0 = 34, x1 = 62;
  const double ratio_before = static_cast<double>(before.px(x1, y)[1]) / before.px(x0, y)[1];
  const double ratio_after = static_cast<double>(v.image.px(x1, y)[1]) / v.image.px(x0, y)[1];
  EXPECT_NEAR(ratio_after, ratio_before, 0.03);
  EXPECT_NEAR(v.image.px(x0, y)[2] / (v.image.px(x0, y)[0] + 1e-9), 140.0 / 90.0, 0.05);  // the new paint's hue
}

TEST(Appearance, StreaksStainOnlyThePaint) {
  View v;
  AppearanceStyle s = no_effects();
  s.p_streaks = 1;
  s.streak_alpha = {0.5, 0.5};
  s.streak_length_px = {30, 30};
  std::mt19937_64 rng(11);
  const core::RgbImage before = v.image;
  // Stains run one way from the rust: with the rust on the left, some direction reaches the paint.
  int paint_changed = 0;
  for (int k = 0; k < 8; ++k) {
    View w;
    repaint(w.image, w.label, w.decal, s, rng);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const bool changed = channel_distance(before, w.image, x, y) > 0;
        const std::size_t i = static_cast<std::size_t>(y) * W + x;
        if (w.decal[i] || w.label[i] == 0 || w.is(x, y, true)) {
          EXPECT_FALSE(changed) << x << "," << y;
        } else {
          paint_changed += changed;
        }
      }
  }
  EXPECT_GT(paint_changed, 0);
}

TEST(Appearance, TheCameraEffectsDegradeTheWholeImage) {
  View v;
  AppearanceStyle s = no_effects();
  s.p_blur = 1;
  s.blur_sigma_px = {1.5, 1.5};
  const core::RgbImage before = v.image;
  std::mt19937_64 rng(5);
  repaint(v.image, v.label, v.decal, s, rng);
  // The decal's checkerboard (20 / 235 alternating) is smoothed towards its mean.
  EXPECT_LT(std::abs(v.image.px(31, 27)[0] - v.image.px(32, 27)[0]), 60);
  EXPECT_EQ(std::abs(before.px(31, 27)[0] - before.px(32, 27)[0]), 215);

  View j;
  s = no_effects();
  s.p_jpeg = 1;
  s.jpeg_quality = {30, 30};
  repaint(j.image, j.label, j.decal, s, rng);
  double se = 0;
  int changed = 0;
  for (std::size_t i = 0; i < j.image.data.size(); ++i) {
    const double d = static_cast<double>(j.image.data[i]) - before.data[i];
    se += d * d;
    changed += d != 0;
  }
  const double psnr = 10 * std::log10(255.0 * 255.0 / (se / j.image.data.size()));
  EXPECT_GT(changed, 100);
  EXPECT_GT(psnr, 20.0);  // degraded, not destroyed
  EXPECT_LT(psnr, 45.0);
}

TEST(Appearance, ShadowsDarkenAndHighlightsBrighten) {
  const View v0;
  AppearanceStyle s = no_effects();
  s.p_shadow = 1;
  s.shadow_depth = {0.5, 0.5};
  s.shadow_soft_px = {1, 1};
  std::mt19937_64 rng(9);
  int halved = 0, darker = 0;
  for (int k = 0; k < 4; ++k) {
    View v;
    repaint(v.image, v.label, v.decal, s, rng);
    for (std::size_t i = 0; i < v.image.data.size(); ++i) {
      EXPECT_LE(v.image.data[i], v0.image.data[i]);
      darker += v.image.data[i] < v0.image.data[i];
      halved += v0.image.data[i] > 100 && std::abs(v.image.data[i] - 0.5 * v0.image.data[i]) <= 1.0;
    }
  }
  EXPECT_GT(darker, 500);
  EXPECT_GT(halved, 100);  // a half-plane's inside: exactly its depth
  s = no_effects();
  s.p_specular = 1;
  View h;
  repaint(h.image, h.label, h.decal, s, rng);
  int brighter = 0;
  for (std::size_t i = 0; i < h.image.data.size(); ++i) {
    EXPECT_GE(h.image.data[i], v0.image.data[i]);
    brighter += h.image.data[i] > v0.image.data[i];
  }
  EXPECT_GT(brighter, 10);
}

TEST(Appearance, SameSeedSameImageAndTheMaskIsTheRenderers) {
  // The appearance changes the image only: the same rng gives the same scene, view and mask in
  // every appearance, and the same image for the same appearance.
  for (const SegAppearance a : {SegAppearance::randomised, SegAppearance::held_out}) {
    std::mt19937_64 r0(21), r1(21), r2(21);
    const inspection::SegSample plain = render_seg_sample(r0, "x");
    const inspection::SegSample one = render_seg_sample(r1, "x", a), two = render_seg_sample(r2, "x", a);
    EXPECT_EQ(one.mask.data, plain.mask.data) << to_string(a);
    EXPECT_EQ(one.image.data, two.image.data) << to_string(a);
    EXPECT_NE(one.image.data, plain.image.data) << to_string(a);
  }
}

TEST(Appearance, TheHeldOutStyleIsAnotherDistribution) {
  // No rust or paint colour of the held-out style is within 15 grey levels (per channel) of any
  // colour training draws (a palette's colour and its jitter): its test images show colours that
  // training never drew.
  const AppearanceStyle t = training_style(), h = held_out_style();
  EXPECT_EQ(h.colour_jitter, 0.0);
  auto far = [&](const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    for (const auto& x : a)
      for (const auto& y : b)
        if ((x - y).cwiseAbs().maxCoeff() - t.colour_jitter < 15) return false;
    return true;
  };
  EXPECT_TRUE(far(h.rust, t.rust));
  EXPECT_TRUE(far(h.paint, t.paint));
  EXPECT_LT(h.jpeg_quality.hi, t.jpeg_quality.hi);
  EXPECT_GT(h.blur_sigma_px.hi, t.blur_sigma_px.hi);
}

TEST(Appearance, BadInputIsNamed) {
  View v;
  std::mt19937_64 rng(1);
  std::vector<std::uint16_t> short_label(10, 0);
  EXPECT_THROW(repaint(v.image, short_label, v.decal, training_style(), rng), core::InputError);
  AppearanceStyle empty = training_style();
  empty.rust.clear();
  EXPECT_THROW(repaint(v.image, v.label, v.decal, empty, rng), core::InputError);
  EXPECT_EQ(seg_appearance_from("held_out"), SegAppearance::held_out);
  EXPECT_THROW(seg_appearance_from("cartoon"), core::InputError);
}
