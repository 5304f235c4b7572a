#pragma once
// Segmentation data: the layout users have (DIR/images/NAME.png|jpg and DIR/masks/NAME.png, mask
// pixel > 0 = defect), and augmentation for training.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "ara/core/image.hpp"
#include "ara/inspection/segnet.hpp"
#include "ara/core/params.hpp"

namespace ara::inspection {

struct SegSample {
  std::string name;     // file stem
  core::RgbImage image;
  Mask mask;            // same size as image; 255 = defect
};

/// Reads every pair in DIR/images and DIR/masks (matched by file stem; images .png/.jpg/.jpeg,
/// masks .png). Throws InputError naming the file for: a missing directory, an image without a
/// mask or a mask without an image, an unreadable file, a size mismatch, or no pairs at all.
std::vector<SegSample> read_seg_dataset(const std::string& dir);
/// Names (stems) of the pairs in DIR without reading the pixels; same checks except sizes.
std::vector<std::string> list_seg_dataset(const std::string& dir);
/// Writes DIR/images/NAME.png and DIR/masks/NAME.png (8-bit, 0/255), creating the directories.
void write_seg_sample(const std::string& dir, const SegSample& sample);
/// Writes a mask as an 8-bit PNG (0/255).
void write_mask_png(const std::string& path, const Mask& mask);
/// The image with defect pixels tinted magenta, a colour that rust and steel do not have (for --overlay).
core::RgbImage overlay(const core::RgbImage& image, const Mask& mask);

struct AugmentParams {
  int crop_width = 160;
  int crop_height = 128;
  bool flips = true;
  double gain = 0.3;
  double channel_gain = 0.08;
  double gamma = 0.25;
  double noise = 4.0;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, crop_width, "px", "a random crop of this size (the whole image when it is smaller)");
    ARA_PARAM(v, crop_height, "px", "");
    ARA_PARAM(v, flips, "", "horizontal and vertical, each with probability 1/2");
    ARA_PARAM(v, gain, "", "brightness gain drawn from [1 - gain, 1 + gain]");
    ARA_PARAM(v, channel_gain, "", "independent per-channel gain (white balance) in [1 -, 1 +]");
    ARA_PARAM(v, gamma, "", "gamma drawn from [1 - gamma, 1 + gamma]");
    ARA_PARAM(v, noise, "", "sigma of additive Gaussian noise, grey levels");
  }

  void validate() const;
};

/// A randomly cropped, flipped and photometrically changed copy (mask cropped and flipped alike).
SegSample augment(const SegSample& sample, const AugmentParams& params, std::mt19937_64& rng);

}  // namespace ara::inspection
