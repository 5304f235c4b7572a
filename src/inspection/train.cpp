#include "ara/inspection/train.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <numeric>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"
#include "ara/inspection/metrics.hpp"
#include "segnet_impl.hpp"

namespace ara::inspection {

void TrainParams::validate() const {
  core::require_in_range("train.epochs", epochs, 1, 100000);
  core::require_in_range("train.learning_rate", learning_rate, 1e-8, 1.0);
  core::require_in_range("train.batch", batch, 1, 4096);
  core::require_in_range("train.validation_fraction", validation_fraction, 0.0, 0.9);
  net.validate();
  augment.validate();
}

namespace {
using Clock = std::chrono::steady_clock;

// A copy of every parameter and buffer (the best epoch's weights).
std::vector<torch::Tensor> snapshot(SegNetModule& net) {
  std::vector<torch::Tensor> s;
  for (const auto& p : net.parameters()) s.push_back(p.detach().clone());
  for (const auto& b : net.buffers()) s.push_back(b.detach().clone());
  return s;
}
void restore(SegNetModule& net, const std::vector<torch::Tensor>& s) {
  torch::NoGradGuard no_grad;
  std::size_t i = 0;
  for (auto& p : net.parameters()) p.copy_(s.at(i++));
  for (auto& b : net.buffers()) b.copy_(s.at(i++));
}

torch::Tensor mask_tensor(const Mask& m) {
  return torch::from_blob(const_cast<std::uint8_t*>(m.data.data()), {1, 1, m.height, m.width}, torch::kUInt8).to(torch::kFloat32).div_(255.0f);
}

// Binary cross-entropy plus the soft-Dice loss of the defect class (robust to class imbalance).
torch::Tensor loss_of(const torch::Tensor& logits, const torch::Tensor& target) {
  const torch::Tensor bce = torch::binary_cross_entropy_with_logits(logits, target);
  const torch::Tensor p = torch::sigmoid(logits);
  const torch::Tensor dice = 1 - (2 * (p * target).sum() + 1) / (p.sum() + target.sum() + 1);
  return bce + dice;
}

struct Checkpoint {
  int epoch = 0;
  int best_epoch = 0;
  double best_iou = -1;
  std::vector<torch::Tensor> best;
};

void save_checkpoint(const std::string& path, const Segmenter& model, torch::optim::Adam& adam, const Checkpoint& c, std::uint64_t seed,
                     std::size_t images) {
  try {
    const std::string tmp = path + ".part";
    torch::serialize::OutputArchive out;
    write_model(out, model);  // a checkpoint is also a valid model file
    torch::serialize::OutputArchive opt;
    adam.save(opt);
    out.write("optimizer", opt);
    out.write("ckpt_epoch", torch::tensor({static_cast<std::int64_t>(c.epoch)}));
    out.write("ckpt_best_epoch", torch::tensor({static_cast<std::int64_t>(c.best_epoch)}));
    out.write("ckpt_best_iou", torch::tensor({c.best_iou}, torch::kFloat64));
    out.write("ckpt_seed", torch::tensor({static_cast<std::int64_t>(seed)}));
    out.write("ckpt_images", torch::tensor({static_cast<std::int64_t>(images)}));
    for (std::size_t i = 0; i < c.best.size(); ++i) out.write(fmt::format("ckpt_best_{}", i), c.best[i]);
    out.save_to(tmp);
    std::filesystem::rename(tmp, path);
  } catch (const c10::Error& e) {
    throw core::InputError(fmt::format("{}: cannot write the checkpoint: {}", path, e.what_without_backtrace()));
  }
}

std::int64_t read_int(torch::serialize::InputArchive& in, const char* key, const std::string& path) {
  torch::Tensor t;
  if (!in.try_read(key, t) || t.numel() != 1) throw core::InputError(fmt::format("{}: not a training checkpoint (no '{}')", path, key));
  return t.item<std::int64_t>();
}
}  // namespace

TrainResult train_segmenter(const std::vector<SegSample>& data, const TrainParams& p, const TrainCallbacks& cb) {
  p.validate();
  if (data.size() < 2) throw core::InputError(fmt::format("training needs at least 2 images, got {}", data.size()));
  for (const auto& s : data)
    if (s.image.width != s.mask.width || s.image.height != s.mask.height || s.image.width <= 0)
      throw core::InputError(fmt::format("training sample '{}': image and mask sizes differ", s.name));

  // The split: a seeded shuffle, the first share held out.
  std::vector<std::size_t> order(data.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 split_rng(p.seed ^ 0x5EEDull);
  std::shuffle(order.begin(), order.end(), split_rng);
  const std::size_t n_val = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(p.validation_fraction * data.size())), 1, data.size() - 1);
  const std::vector<std::size_t> val(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n_val));
  const std::vector<std::size_t> train_set(order.begin() + static_cast<std::ptrdiff_t>(n_val), order.end());

  // Resuming: one read of the checkpoint gives the network, the training state and Adam's.
  torch::serialize::InputArchive in;
  if (!p.resume.empty()) in = read_archive(p.resume);
  Segmenter model = p.resume.empty() ? Segmenter(p.net, p.seed) : model_from(in, p.resume);
  SegNetModule& net = *model.impl().net;
  torch::optim::Adam adam(net.parameters(), torch::optim::AdamOptions(p.learning_rate));
  Checkpoint ck;
  if (!p.resume.empty()) {
    ck.epoch = static_cast<int>(read_int(in, "ckpt_epoch", p.resume));
    ck.best_epoch = static_cast<int>(read_int(in, "ckpt_best_epoch", p.resume));
    if (read_int(in, "ckpt_seed", p.resume) != static_cast<std::int64_t>(p.seed) ||
        read_int(in, "ckpt_images", p.resume) != static_cast<std::int64_t>(data.size()))
      throw core::InputError(fmt::format("{}: the checkpoint was made with another seed or data set (the split would differ)", p.resume));
    torch::Tensor iou;
    in.read("ckpt_best_iou", iou);
    ck.best_iou = iou.item<double>();
    ck.best = snapshot(net);
    for (std::size_t i = 0; i < ck.best.size(); ++i) in.read(fmt::format("ckpt_best_{}", i), ck.best[i]);
    torch::serialize::InputArchive opt;
    if (!in.try_read("optimizer", opt)) throw core::InputError(fmt::format("{}: not a training checkpoint (no optimizer state)", p.resume));
    adam.load(opt);
  }

  std::vector<EpochReport> epochs;
  const int steps = static_cast<int>((train_set.size() + p.batch - 1) / p.batch);
  const int first_epoch = ck.epoch + 1, last_epoch = ck.epoch + p.epochs;
  for (int epoch = first_epoch; epoch <= last_epoch; ++epoch) {
    const auto t0 = Clock::now();
    std::mt19937_64 rng(p.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(epoch));  // per epoch: resumable
    torch::manual_seed(p.seed + static_cast<std::uint64_t>(epoch));
    std::vector<std::size_t> train = train_set;  // each epoch's order from its own seed: resumable
    std::shuffle(train.begin(), train.end(), rng);
    net.train();
    double loss_sum = 0;
    for (int step = 0; step < steps; ++step) {
      std::vector<torch::Tensor> xs, ys;
      for (std::size_t i = static_cast<std::size_t>(step) * p.batch; i < std::min(train.size(), static_cast<std::size_t>(step + 1) * p.batch); ++i) {
        const SegSample a = augment(data[train[i]], p.augment, rng);
        xs.push_back(pad_to_multiple(to_tensor(a.image)));
        ys.push_back(pad_to_multiple(mask_tensor(a.mask)));
      }
      // Crops of images smaller than the crop size differ in size: train those one at a time.
      const bool same = std::all_of(xs.begin(), xs.end(), [&](const torch::Tensor& t) { return t.sizes() == xs.front().sizes(); });
      torch::Tensor loss;
      adam.zero_grad();
      if (same) {
        loss = loss_of(net.forward(torch::cat(xs)), torch::cat(ys));
        loss.backward();
      } else {
        for (std::size_t k = 0; k < xs.size(); ++k) {
          torch::Tensor l = loss_of(net.forward(xs[k]), ys[k]) / static_cast<double>(xs.size());
          l.backward();
          loss = k == 0 ? l.detach() : loss + l.detach();
        }
      }
      adam.step();
      loss_sum += loss.item<double>();
      if (cb.on_step) cb.on_step(epoch, step + 1, steps, loss_sum / (step + 1));
    }
    net.eval();
    SegCounts counts;
    for (std::size_t i : val) counts.add(model.segment(data[i].image), data[i].mask);
    EpochReport r{epoch, loss_sum / steps, counts.iou(), std::chrono::duration<double>(Clock::now() - t0).count()};
    if (r.validation_iou > ck.best_iou) {
      ck.best_iou = r.validation_iou;
      ck.best_epoch = epoch;
      ck.best = snapshot(net);
    }
    ck.epoch = epoch;
    epochs.push_back(r);
    if (!p.checkpoint.empty()) save_checkpoint(p.checkpoint, model, adam, ck, p.seed, data.size());
    if (cb.on_epoch) cb.on_epoch(r);
  }
  restore(net, ck.best);
  net.eval();
  return {std::move(model), ck.best_epoch, std::move(epochs), train_set.size(), val.size()};
}

SegEvaluation evaluate(const Segmenter& model, const std::vector<SegSample>& data) {
  SegCounts counts;
  std::vector<double> ms;
  for (const auto& s : data) {
    const auto t0 = Clock::now();
    const Mask m = model.segment(s.image);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    counts.add(m, s.mask);
  }
  SegEvaluation e{counts.iou(), counts.f1(), counts.precision(), counts.recall(), data.size(), 0.0};
  if (!ms.empty()) {
    std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
    e.median_ms = ms[ms.size() / 2];
  }
  return e;
}

}  // namespace ara::inspection
