#include "ara/inspection/metrics.hpp"

#include <fmt/format.h>

#include "ara/core/error.hpp"

namespace ara::inspection {

void SegCounts::add(const Mask& p, const Mask& t) {
  if (p.width != t.width || p.height != t.height || p.data.size() != t.data.size())
    throw core::InputError(fmt::format("segmentation scores: predicted {}x{} against a {}x{} truth", p.width, p.height, t.width, t.height));
  for (std::size_t i = 0; i < p.data.size(); ++i) add(p.data[i] != 0, t.data[i] != 0);
}

}  // namespace ara::inspection
