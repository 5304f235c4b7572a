#pragma once
// Small checks used by the parameter structs' validate(): each throws ParameterError naming the field.
#include <string_view>

namespace ara::core {

/// Throws ParameterError unless `value` is finite.
void require_finite(std::string_view field, double value);
/// Throws ParameterError unless `value` is finite and > 0.
void require_positive(std::string_view field, double value);
/// Throws ParameterError unless `value` is finite and >= 0.
void require_non_negative(std::string_view field, double value);
/// Throws ParameterError unless `lo <= value <= hi` (and finite).
void require_in_range(std::string_view field, double value, double lo, double hi);
/// Throws ParameterError unless `lo < hi` (both finite); names both fields.
void require_ordered(std::string_view lo_field, double lo, std::string_view hi_field, double hi);

}  // namespace ara::core
