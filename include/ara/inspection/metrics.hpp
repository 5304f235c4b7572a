#pragma once
// Pixel counts and scores of the defect class.
#include <cstdint>

#include "ara/inspection/segnet.hpp"

namespace ara::inspection {

struct SegCounts {
  std::uint64_t tp = 0, fp = 0, fn = 0, tn = 0;
  /// Adds a prediction against the truth (same size; throws InputError otherwise).
  void add(const Mask& predicted, const Mask& truth);
  void add(bool predicted, bool truth) {
    tp += predicted && truth, fp += predicted && !truth, fn += !predicted && truth, tn += !predicted && !truth;
  }
  SegCounts& operator+=(const SegCounts& o) {
    tp += o.tp, fp += o.fp, fn += o.fn, tn += o.tn;
    return *this;
  }
  // Defect-class scores; 1 when the denominator is 0 (nothing to find and nothing found).
  double iou() const { return ratio(tp, tp + fp + fn); }
  double precision() const { return ratio(tp, tp + fp); }
  double recall() const { return ratio(tp, tp + fn); }
  double f1() const { return ratio(2 * tp, 2 * tp + fp + fn); }

 private:
  static double ratio(std::uint64_t a, std::uint64_t b) { return b == 0 ? 1.0 : static_cast<double>(a) / static_cast<double>(b); }
};

}  // namespace ara::inspection
