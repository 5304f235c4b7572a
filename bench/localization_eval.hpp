#pragma once
// Accuracy of ArUco localization on seeded rendered views whose base pose is known.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "ara/localization/marker_localizer.hpp"

namespace ara::bench {

struct LocalizationEvalOptions {
  int views = 300;         // clean views (plus a third as many cut off and occluded each)
  std::uint64_t seed = 1;
  localization::LocalizerParams localizer;  // the configuration's (`--config`)
};

/// Views of a marker on a floor plate from 0.3-1.0 m, tilts up to 60 deg, image noise and blur;
/// views with the marker cut off by the border (no pose may come back) and partly occluded.
/// Returns per-distance-bin position and yaw errors of the base pose (median, 95th percentile).
nlohmann::json evaluate_localization(const LocalizationEvalOptions& options);

}  // namespace ara::bench
