// The model file's header without libtorch: segnet.cpp moves its fields in and out of the archive.
#include <limits>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"
#include "ara/inspection/segnet.hpp"

namespace ara::inspection {
namespace {
constexpr std::int64_t kFormat = 1;  // version of the model file's header

// The file stores int64: a value beyond int would wrap into one that passes validate().
int narrow(std::int64_t value, const std::string& field, const std::string& path) {
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    throw core::InputError(fmt::format("{}: the model's header describes no valid network: {} = {} is out of range", path, field, value));
  return static_cast<int>(value);
}
}  // namespace

void SegNetConfig::validate() const {
  for (std::size_t i = 0; i < widths.size(); ++i) core::require_in_range(fmt::format("segnet.widths[{}]", i), widths[i], 1, 512);
  core::require_in_range("segnet.kernel", kernel, 1, 11);
  if (kernel % 2 == 0) throw core::ParameterError(fmt::format("segnet.kernel = {}: must be odd", kernel));
}

ModelHeader header_of(const SegNetConfig& c) {
  return {std::vector<std::int64_t>{kFormat}, std::vector<std::int64_t>(c.widths.begin(), c.widths.end()),
          std::vector<std::int64_t>{c.kernel}, std::vector<std::int64_t>{c.skips}};
}

SegNetConfig config_from_header(const ModelHeader& h, const std::string& path) {
  if (!h.format || !h.widths || !h.kernel || !h.skips)
    throw core::InputError(fmt::format("{}: not an ara segmentation model (no ara_segnet header)", path));
  if (h.format->size() != 1 || h.format->front() != kFormat)
    throw core::InputError(fmt::format("{}: model format {} is not the supported {}", path,
                                       h.format->size() == 1 ? h.format->front() : -1, kFormat));
  if (h.widths->size() != 5 || h.kernel->size() != 1 || h.skips->size() != 1)
    throw core::InputError(fmt::format("{}: malformed ara_segnet header", path));
  SegNetConfig c;
  for (int i = 0; i < 5; ++i) c.widths[i] = narrow((*h.widths)[i], fmt::format("segnet.widths[{}]", i), path);
  c.kernel = narrow(h.kernel->front(), "segnet.kernel", path);
  if (h.skips->front() != 0 && h.skips->front() != 1)
    throw core::InputError(fmt::format("{}: the model's header describes no valid network: segnet.skips = {} is not 0 or 1",
                                       path, h.skips->front()));
  c.skips = h.skips->front() == 1;
  try {
    c.validate();
  } catch (const core::ParameterError& e) {
    throw core::InputError(fmt::format("{}: the model's header describes no valid network: {}", path, e.what()));
  }
  return c;
}

}  // namespace ara::inspection
