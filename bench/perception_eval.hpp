#pragma once
// Accuracy of the switching perception against the seeded scenes of world::perception_scenes, for
// ours and for the paper's method (Eq. 1-4, Algorithms 1 and 2), side by side.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ara/perception/switching.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "ara/world/scenes.hpp"

namespace ara::bench {

struct MethodOutcome {
  std::string mode;            // mobile, inchworm, none
  bool correct = false;        // mode as expected and, with a landing, on an expected member
  bool unsafe = false;         // a returned footprint not fully on steel
  bool missed = false;         // a landing exists but none was returned
  double normal_error_deg = -1;  // of the surface the method used, against its member (-1: none)
  double centroid_error_mm = -1;
};

struct SceneOutcome {
  std::string name, kind, expected;
  MethodOutcome ours, paper;
  double total_ms = 0;
};

struct EvalOptions {
  std::uint64_t seed = 1;
  std::string robot_yaml;   // camera mount
  perception::SwitchingParams params;
  world::CameraModel camera;
};

std::vector<SceneOutcome> evaluate_scenes(const EvalOptions& options);
/// Per method: decision accuracy, unsafe and missed rates, normal and centroid errors (median, max).
nlohmann::json summarise(const std::vector<SceneOutcome>& outcomes);

/// The Decision as the `ara perceive --json` object.
nlohmann::json decision_json(const perception::Decision& d);

}  // namespace ara::bench
