#pragma once
// How corroded steel looks in photographs, drawn at random over a rendered view for the inspection
// CNN's data (domain randomisation). The renderer paints rust one red-brown and paint one grey, so a
// network trained on it separates them by colour alone (IoU 0.9986 on its own data, 0.50 on real
// photographs). `repaint` keeps the renderer's geometry, shading and labels and changes what a
// camera would make of them: the rust's colours (orange to dark brown and black, mottled, pitted,
// flaking to bare metal), the paint's colour and texture, rust streaks running over the paint, a
// background, cast shadows, specular highlights, blur, sensor noise and JPEG artefacts. The mask
// is never changed: every effect changes appearance only.
//
// Two styles: `training_style()`, what the shipped model is trained on, and `held_out_style()`, a
// generator with other statistics (other rust and paint colours, no primer, other strengths of the
// effects) that no training image is drawn from.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ara/core/image.hpp"

namespace ara::bench {

/// Which look a generated set has: the renderer's own, or one of the two styles.
enum class SegAppearance { rendered, randomised, held_out };
const char* to_string(SegAppearance a);
/// "rendered", "randomised" or "held_out"; InputError naming the word otherwise.
SegAppearance seg_appearance_from(const std::string& word);

struct Range {
  double lo = 0.0, hi = 0.0;
};

/// The distributions of one style. Each effect happens with its probability, independently; a
/// probability of 0 turns it off (the tests turn them on one at a time).
struct AppearanceStyle {
  std::vector<Eigen::Vector3d> rust;   // RGB (0-255): two are drawn per image and mixed by noise
  std::vector<Eigen::Vector3d> paint;  // RGB: one per member in view
  double colour_jitter = 0.0;          // grey levels, uniform per channel, added to each colour drawn
  double p_rust = 1.0;                 // rust recoloured
  Range rust_scale_px{4, 30};          // the mottle's noise scale
  double p_pits = 0.5;                 // dark pits in the rust
  Range pit_density{0.02, 0.12};       // share of rust pixels
  double p_flakes = 0.3;               // bare metal where the rust has flaked off (still corrosion)
  Range flake_density{0.02, 0.1};
  double p_paint = 1.0;                // paint recoloured
  Range paint_texture{0.0, 0.15};      // multiplicative noise amplitude on the paint
  double p_streaks = 0.35;             // rust stains running over the paint in one direction (not corrosion)
  Range streak_alpha{0.1, 0.35};
  Range streak_length_px{10, 60};
  double p_background = 1.0;           // pixels that hit no steel get a random noisy gradient
  double p_shadow = 0.4;               // a soft-edged cast shadow over part of the view
  Range shadow_depth{0.35, 0.8};       // the shadowed side's factor
  Range shadow_soft_px{1, 30};         // width of its edge
  double p_specular = 0.3;             // 1-3 bright blobs
  Range specular_gain{60, 180};        // grey levels at the blob's centre
  Range specular_sigma_px{4, 25};
  double p_blur = 0.5;
  Range blur_sigma_px{0.3, 1.5};
  double p_noise = 0.7;
  Range noise_sigma{1, 8};             // grey levels
  double p_jpeg = 0.6;
  Range jpeg_quality{30, 95};
};

AppearanceStyle training_style();
AppearanceStyle held_out_style();
/// Every effect off, the palettes of the training style: a base the tests turn effects on from.
AppearanceStyle no_effects();

/// Repaints `image` in place. `label` is the renderer's label image (member index + 1, with
/// world::kDefectBit on rust; 0 where no steel was hit), `decal` marks the pixels of ArUco decals
/// (kept as rendered, apart from the effects over the whole image: shadow, highlights, blur, noise,
/// JPEG). The shading of each pixel (its luminance over its material's rendered colour) is kept.
/// Deterministic in `rng`. InputError when the sizes differ.
void repaint(core::RgbImage& image, const std::vector<std::uint16_t>& label, const std::vector<std::uint8_t>& decal, const AppearanceStyle& style,
             std::mt19937_64& rng);

}  // namespace ara::bench
