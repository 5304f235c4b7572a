#include <malloc.h>

#include <algorithm>
#include <filesystem>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "segnet_impl.hpp"

namespace ara::inspection {
namespace F = torch::nn::functional;

SegNetModule::SegNetModule(const SegNetConfig& c) : skips_(c.skips) {
  c.validate();
  const int pad = c.kernel / 2;
  auto conv = [&](int in, int out) { return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, c.kernel).padding(pad).bias(false)); };
  int channels = 3;
  for (int i = 0; i < 5; ++i) {
    enc_conv_.push_back(register_module(fmt::format("enc{}_conv", i + 1), conv(channels, c.widths[i])));
    enc_bn_.push_back(register_module(fmt::format("enc{}_bn", i + 1), torch::nn::BatchNorm2d(c.widths[i])));
    channels = c.widths[i];
  }
  for (int i = 0; i < 5; ++i) {
    const int out = c.widths[std::max(0, 3 - i)];  // decoders mirror the encoders: w4, w3, w2, w1, w1
    const int skip = c.skips ? c.widths[4 - i] : 0;  // decoder i+1 meets encoder 5-i's features
    dec_conv_.push_back(register_module(fmt::format("dec{}_conv", i + 1), conv(channels + skip, out)));
    dec_bn_.push_back(register_module(fmt::format("dec{}_bn", i + 1), torch::nn::BatchNorm2d(out)));
    channels = out;
  }
  classifier_ = register_module("classifier", torch::nn::Conv2d(torch::nn::Conv2dOptions(channels, 1, 1)));
}

torch::Tensor SegNetModule::forward(torch::Tensor x) {
  std::vector<torch::Tensor> features;  // each encoder's output before its pooling
  for (std::size_t i = 0; i < enc_conv_.size(); ++i) {
    features.push_back(torch::relu(enc_bn_[i](enc_conv_[i](x))));
    x = F::max_pool2d(features.back(), F::MaxPool2dFuncOptions(2));
  }
  for (std::size_t i = 0; i < dec_conv_.size(); ++i) {
    x = F::interpolate(x, F::InterpolateFuncOptions().scale_factor(std::vector<double>{2.0, 2.0}).mode(torch::kBilinear).align_corners(false));
    if (skips_) x = torch::cat({x, features[features.size() - 1 - i]}, 1);
    x = torch::relu(dec_bn_[i](dec_conv_[i](x)));
  }
  return classifier_(x);
}

torch::Tensor to_tensor(const core::RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.data.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw core::InputError(fmt::format("segmentation input: an empty or inconsistent {}x{} image", image.width, image.height));
  const torch::Tensor hwc = torch::from_blob(const_cast<std::uint8_t*>(image.data.data()), {image.height, image.width, 3}, torch::kUInt8);
  return hwc.permute({2, 0, 1}).unsqueeze(0).to(torch::kFloat32).div_(255.0f).sub_(0.5f).contiguous();
}

torch::Tensor pad_to_multiple(const torch::Tensor& x) {
  const std::int64_t h = x.size(2), w = x.size(3);
  const std::int64_t ph = (kSizeMultiple - h % kSizeMultiple) % kSizeMultiple, pw = (kSizeMultiple - w % kSizeMultiple) % kSizeMultiple;
  if (ph == 0 && pw == 0) return x;
  return F::pad(x, F::PadFuncOptions({0, pw, 0, ph}).mode(torch::kReplicate));
}

Segmenter::Segmenter(const SegNetConfig& config, std::uint64_t seed) : impl_(std::make_unique<Impl>()) {
  torch::manual_seed(seed);
  impl_->config = config;
  impl_->net = std::make_shared<SegNetModule>(config);
  impl_->net->eval();
}
Segmenter::Segmenter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Segmenter::~Segmenter() = default;
Segmenter::Segmenter(Segmenter&&) noexcept = default;
Segmenter& Segmenter::operator=(Segmenter&&) noexcept = default;

namespace {
// The header's fields in the archive, by name.
using HeaderField = std::optional<std::vector<std::int64_t>> ModelHeader::*;
constexpr std::pair<const char*, HeaderField> kHeaderFields[] = {{"ara_segnet_format", &ModelHeader::format},
                                                                 {"ara_segnet_widths", &ModelHeader::widths},
                                                                 {"ara_segnet_kernel", &ModelHeader::kernel},
                                                                 {"ara_segnet_skips", &ModelHeader::skips}};

ModelHeader read_header(torch::serialize::InputArchive& archive) {
  ModelHeader header;
  for (const auto& [name, field] : kHeaderFields) {
    torch::Tensor t;
    if (!archive.try_read(name, t)) continue;
    const torch::Tensor values = t.flatten().to(torch::kInt64).contiguous();
    header.*field = std::vector<std::int64_t>(values.data_ptr<std::int64_t>(), values.data_ptr<std::int64_t>() + values.numel());
  }
  return header;
}
}  // namespace

void write_model(torch::serialize::OutputArchive& archive, const Segmenter& model) {
  const ModelHeader header = header_of(model.config());
  for (const auto& [name, field] : kHeaderFields) archive.write(name, torch::tensor(*(header.*field)));
  model.impl().net->save(archive);
}

void Segmenter::save(const std::string& path) const {
  try {
    torch::serialize::OutputArchive archive;
    write_model(archive, *this);
    archive.save_to(path);
  } catch (const c10::Error& e) {
    throw core::InputError(fmt::format("{}: cannot write the model: {}", path, e.what_without_backtrace()));
  }
}

torch::serialize::InputArchive read_archive(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw core::InputError(fmt::format("{}: no such model file", path));
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw core::InputError(fmt::format("{}: not a model file (libtorch could not read it)", path));
  }
  return archive;
}

Segmenter Segmenter::load(const std::string& path) {
  torch::serialize::InputArchive archive = read_archive(path);
  return model_from(archive, path);
}

Segmenter model_from(torch::serialize::InputArchive& archive, const std::string& path) {
  auto impl = std::make_unique<Segmenter::Impl>();
  impl->config = config_from_header(read_header(archive), path);
  impl->net = std::make_shared<SegNetModule>(impl->config);
  try {
    impl->net->load(archive);
  } catch (const c10::Error& e) {
    throw core::InputError(fmt::format("{}: the weights do not match the network (widths {}, kernel {}, skips {}): {}", path,
                                       fmt::join(impl->config.widths, " "), impl->config.kernel, impl->config.skips, e.what_without_backtrace()));
  }
  // Shapes: load() copies by name; a weight of the wrong shape throws above, a missing one too.
  impl->net->eval();
  return Segmenter(std::move(impl));
}

std::vector<float> Segmenter::probability(const core::RgbImage& image) const {
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  const torch::Tensor x = to_tensor(image);
  const torch::Tensor p = torch::sigmoid(impl_->net->forward(pad_to_multiple(x)))
                              .slice(2, 0, image.height)
                              .slice(3, 0, image.width)
                              .contiguous();
  const float* data = p.data_ptr<float>();
  return std::vector<float>(data, data + static_cast<std::size_t>(image.width) * image.height);
}

Mask Segmenter::segment(const core::RgbImage& image, double threshold) const {
  const std::vector<float> p = probability(image);
  Mask m(image.width, image.height);
  for (std::size_t i = 0; i < p.size(); ++i) m.data[i] = p[i] > threshold ? 255 : 0;
  return m;
}

const SegNetConfig& Segmenter::config() const { return impl_->config; }

std::size_t Segmenter::parameter_count() const {
  std::size_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += static_cast<std::size_t>(p.numel());
  return n;
}

int set_inference_threads(int threads) {
  const int n = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  torch::set_num_threads(n);
  // An inference allocates and frees about 80 MB of activations. glibc serves blocks that large with
  // fresh mmaps, so every inference page-faulted all of it in again: 88 ms instead of 30 (measured,
  // 320x240, one thread). Keep such blocks in the heap instead.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  at::globalContext().setFlushDenormal(true);  // denormals are slow and change no decision
  return torch::get_num_threads();
}

}  // namespace ara::inspection
