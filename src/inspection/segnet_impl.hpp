#pragma once
// The libtorch module behind Segmenter (private to ara::inspection: training uses it directly).
#include <torch/torch.h>

#include "ara/core/image.hpp"
#include "ara/inspection/segnet.hpp"

namespace ara::inspection {

class SegNetModule : public torch::nn::Module {
 public:
  explicit SegNetModule(const SegNetConfig& config);
  /// x: N x 3 x H x W with H and W multiples of kSizeMultiple; returns N x 1 x H x W logits.
  torch::Tensor forward(torch::Tensor x);

 private:
  std::vector<torch::nn::Conv2d> enc_conv_, dec_conv_;
  std::vector<torch::nn::BatchNorm2d> enc_bn_, dec_bn_;
  torch::nn::Conv2d classifier_{nullptr};
  bool skips_ = true;
};

struct Segmenter::Impl {
  SegNetConfig config;
  std::shared_ptr<SegNetModule> net;
};

/// Writes the model's header (format, widths, kernel) and weights into `archive`.
void write_model(torch::serialize::OutputArchive& archive, const Segmenter& model);

/// A libtorch archive read from `path`; InputError when it is missing or unreadable.
torch::serialize::InputArchive read_archive(const std::string& path);
/// The model in an archive written by write_model (a model file or a checkpoint), with the header
/// checks Segmenter::load documents; `path` names it in errors.
Segmenter model_from(torch::serialize::InputArchive& archive, const std::string& path);

/// An RGB image as a 1 x 3 x H x W float tensor in [-0.5, 0.5].
torch::Tensor to_tensor(const core::RgbImage& image);
/// Pads N x C x H x W on the right and bottom (edge values) to multiples of kSizeMultiple.
torch::Tensor pad_to_multiple(const torch::Tensor& x);

}  // namespace ara::inspection
