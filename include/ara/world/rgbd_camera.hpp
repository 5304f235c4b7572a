#pragma once
// A simulated RGB-D camera (ASUS Xtion Pro Live model) that ray-casts a World with Embree.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ara/core/camera.hpp"
#include "ara/core/cloud.hpp"
#include "ara/core/image.hpp"
#include "ara/world/world.hpp"
#include "ara/core/params.hpp"

namespace ara::core {
class YamlMap;
}

namespace ara::world {

/// Axial depth noise sigma(z) = base + quadratic * (z - reference)^2 (Nguyen, Izadi, Lovell 2012).
struct DepthNoise {
  bool enabled = true;
  double base = 0.0012;
  double quadratic = 0.0019;
  double reference = 0.4;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, enabled, "", "");
    ARA_PARAM(v, base, "m", "");
    ARA_PARAM(v, quadratic, "1/m", "sigma(z) = base + quadratic (z - reference)^2 (Nguyen, Izadi, Lovell 2012)");
    ARA_PARAM(v, reference, "m", "");
  }

  double sigma(double z) const { return base + quadratic * (z - reference) * (z - reference); }
};

struct CameraModel {
  core::CameraIntrinsics intrinsics;
  DepthNoise noise;
  double min_range = 0.4;
  double max_range = 3.5;
  double dropout = 0.0;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, intrinsics, "", "");
    ARA_PARAM(v, noise, "", "");
    ARA_PARAM(v, min_range, "m", "depth (optical z) below which pixels are invalid");
    ARA_PARAM(v, max_range, "m", "depth above which pixels are invalid");
    ARA_PARAM(v, dropout, "", "probability that a valid pixel is reported NaN, [0, 1)");
  }

  /// Throws ParameterError naming the bad field and its value.
  void validate() const;
  /// Reads the keys of config/camera.yaml (all optional, defaults above); validates.
  static CameraModel from_yaml(const core::YamlMap& map);
  /// The `camera:` mapping of a camera config file's text; `source` names it in errors.
  static CameraModel parse(const std::string& yaml, const std::string& source);
  static CameraModel load(const std::string& path);
};

/// Ground-truth label of a pixel as written to labels PNGs: bits 0-14 member index + 1 (0: nothing
/// hit), bit 15 set where the hit is on corroded steel.
inline constexpr std::uint16_t kDefectBit = 0x8000;

struct RgbdFrame {
  core::Cloud cloud;                 // organised, optical frame, NaN where invalid
  core::RgbImage rgb;                // shaded colour image of the same pixels
  std::vector<std::uint16_t> label;  // per pixel, see kDefectBit; set wherever steel is hit
  core::Mono16Image labels() const;  // `label` as an image
};

class RgbdCamera {
 public:
  /// Builds the ray-casting scene (triangulated members) once; the world is copied.
  RgbdCamera(World world, CameraModel model);
  ~RgbdCamera();
  RgbdCamera(const RgbdCamera&) = delete;
  RgbdCamera& operator=(const RgbdCamera&) = delete;

  /// Renders one frame from T_world_camera (optical frame); the same seed gives the same frame.
  RgbdFrame render(const Eigen::Isometry3d& T_world_camera, std::uint64_t seed) const;
  /// Same, reusing `out`'s buffers (no allocation once sized).
  void render(const Eigen::Isometry3d& T_world_camera, std::uint64_t seed, RgbdFrame& out) const;

  const World& world() const;
  const CameraModel& model() const;
  /// Triangles in the scene (for reports).
  std::size_t triangle_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ara::world
