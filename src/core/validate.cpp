#include "ara/core/validate.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ara/core/error.hpp"

namespace ara::core {

void require_finite(std::string_view field, double value) {
  if (!std::isfinite(value)) throw ParameterError(fmt::format("{} must be finite, got {}", field, value));
}

void require_positive(std::string_view field, double value) {
  if (!std::isfinite(value) || value <= 0.0)
    throw ParameterError(fmt::format("{} must be a finite number > 0, got {}", field, value));
}

void require_non_negative(std::string_view field, double value) {
  if (!std::isfinite(value) || value < 0.0)
    throw ParameterError(fmt::format("{} must be a finite number >= 0, got {}", field, value));
}

void require_in_range(std::string_view field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw ParameterError(fmt::format("{} must be in [{}, {}], got {}", field, lo, hi, value));
}

void require_ordered(std::string_view lo_field, double lo, std::string_view hi_field, double hi) {
  require_finite(lo_field, lo);
  require_finite(hi_field, hi);
  if (!(lo < hi)) throw ParameterError(fmt::format("{} ({}) must be less than {} ({})", lo_field, lo, hi_field, hi));
}

}  // namespace ara::core

#include "ara/core/camera.hpp"

namespace ara::core {

void CameraIntrinsics::validate() const {
  require_in_range("intrinsics.width", width, 1, 16384);
  require_in_range("intrinsics.height", height, 1, 16384);
  require_positive("intrinsics.fx", fx);
  require_positive("intrinsics.fy", fy);
  require_finite("intrinsics.cx", cx);
  require_finite("intrinsics.cy", cy);
}

}  // namespace ara::core
