#pragma once
// Training the segmentation network: Adam (the paper's learning rate 1e-4 by default) on augmented
// crops, validation IoU per epoch on a held-out share of the data, checkpoints every epoch, resume,
// deterministic for a seed (at a fixed thread count).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ara/inspection/dataset.hpp"
#include "ara/inspection/segnet.hpp"
#include "ara/core/params.hpp"

namespace ara::inspection {

struct TrainParams {
  int epochs = 40;
  double learning_rate = 1e-4;
  int batch = 8;
  SegNetConfig net;
  std::uint64_t seed = 1;
  double validation_fraction = 0.15;
  AugmentParams augment;
  std::string checkpoint;        // written after every epoch when not empty
  std::string resume;            // a checkpoint to continue from (its epoch count, weights, optimiser, best)

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, epochs, "", "passes over the training images");
    ARA_PARAM(v, learning_rate, "", "Adam, as the paper");
    ARA_PARAM(v, batch, "", "crops per step");
    ARA_PARAM(v, net, "", "ignored when resuming (the checkpoint's network is used)");
    ARA_PARAM(v, seed, "", "weights, split, shuffling and augmentation");
    ARA_PARAM(v, validation_fraction, "", "share of the images held out for the per-epoch IoU (at least 1)");
    ARA_PARAM(v, augment, "", "");
  }

  void validate() const;
};

struct EpochReport {
  int epoch = 0;                 // 1-based
  double loss = 0.0;             // mean training loss of the epoch
  double validation_iou = 0.0;   // defect IoU on the validation images (full size)
  double seconds = 0.0;
};

struct TrainResult {
  Segmenter model;               // the weights of the epoch with the best validation IoU
  int best_epoch = 0;
  std::vector<EpochReport> epochs;  // this run's epochs (after a resume: the new ones)
  std::size_t train_images = 0, validation_images = 0;
};

struct TrainCallbacks {
  std::function<void(int epoch, int step, int steps, double loss)> on_step;  // may be empty
  std::function<void(const EpochReport&)> on_epoch;                         // may be empty
};

/// Trains on `data` (at least 2 samples). Throws InputError for an empty data set, a bad
/// checkpoint to resume from, or one whose data split does not match.
TrainResult train_segmenter(const std::vector<SegSample>& data, const TrainParams& params, const TrainCallbacks& callbacks = {});

/// Segments every sample and scores the defect class.
struct SegEvaluation {
  double iou = 0, f1 = 0, precision = 0, recall = 0;
  std::size_t images = 0;
  double median_ms = 0;          // per image
};
SegEvaluation evaluate(const Segmenter& model, const std::vector<SegSample>& data);

}  // namespace ara::inspection
