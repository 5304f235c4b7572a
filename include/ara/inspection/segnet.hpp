#pragma once
// The paper's encoder-decoder CNN for corrosion segmentation (Section III-C, Fig. 8): five encoders
// (7x7 convolution, batch normalisation, ReLU, 2x2 max-pooling), five decoders (bilinear 2x
// up-sampling, convolution, batch normalisation, ReLU) and a per-pixel classifier (defect vs
// healthy steel). libtorch stays behind this header.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ara/core/image.hpp"
#include "ara/core/params.hpp"

namespace ara::inspection {

struct SegNetConfig {
  std::array<int, 5> widths{8, 16, 32, 32, 32};
  int kernel = 7;
  bool skips = true;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, widths, "", "output channels of encoders 1..5; decoder k mirrors encoder 5-k");
    ARA_PARAM(v, kernel, "", "convolution size of encoders and decoders (odd), paper: 7");
    ARA_PARAM(v, skips, "", "decoder k also sees encoder 6-k's features at its scale (concatenated); the paper's text has none: without them IoU stays far below 0.8 (docs/inspection.md)");
  }

  /// Throws ParameterError naming the field: widths in [1, 512], kernel odd in [1, 11].
  void validate() const;
  bool operator==(const SegNetConfig&) const = default;
};

/// The header of a model file: each field's integers as stored, nullopt where the file has none.
struct ModelHeader {
  std::optional<std::vector<std::int64_t>> format, widths, kernel, skips;
  bool operator==(const ModelHeader&) const = default;
};
/// The header that describes `config`, as save() writes it.
ModelHeader header_of(const SegNetConfig& config);
/// The network a model file's header describes (torch-free, so it is fuzzed alone). Throws
/// InputError naming `path` when a field is missing or has the wrong count, the format is not the
/// supported one, or the network is not valid.
SegNetConfig config_from_header(const ModelHeader& header, const std::string& path);

/// Input sizes are padded up to a multiple of this (five 2x2 poolings) and the output cropped back.
inline constexpr int kSizeMultiple = 32;

/// A binary defect mask: one byte per pixel, 255 = defect, 0 = healthy steel (or anything else).
struct Mask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;
  Mask() = default;
  Mask(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h, 0) {}
  std::uint8_t at(int u, int v) const { return data[static_cast<std::size_t>(v) * width + u]; }
  std::uint8_t& at(int u, int v) { return data[static_cast<std::size_t>(v) * width + u]; }
};

class Segmenter {
 public:
  /// A network with fresh (seeded) weights.
  explicit Segmenter(const SegNetConfig& config, std::uint64_t seed = 1);
  ~Segmenter();
  Segmenter(Segmenter&&) noexcept;
  Segmenter& operator=(Segmenter&&) noexcept;

  /// Loads a model written by save(). Throws InputError when the file is missing, is not an ara
  /// segmentation model, or its weights do not match the network its header describes.
  static Segmenter load(const std::string& path);
  /// Writes the configuration and the weights; throws InputError when it cannot be written.
  void save(const std::string& path) const;

  /// Defect probability per pixel (row-major, image size), in inference mode.
  std::vector<float> probability(const core::RgbImage& image) const;
  /// probability() > threshold as a mask.
  Mask segment(const core::RgbImage& image, double threshold = 0.5) const;

  const SegNetConfig& config() const;
  std::size_t parameter_count() const;

  struct Impl;  // the libtorch module (src/inspection/segnet_impl.hpp), for loading and training
  explicit Segmenter(std::unique_ptr<Impl> impl);
  Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Sets the number of CPU threads libtorch uses (0: one per hardware thread) and returns the count;
/// also tunes the process for inference: freed activation buffers stay in the heap (glibc's mmap
/// threshold raised to 256 MB: 3x faster) and denormals flush to zero. Call it once, before use.
int set_inference_threads(int threads);

}  // namespace ara::inspection
