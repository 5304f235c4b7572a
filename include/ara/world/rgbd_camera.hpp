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

/// Structured-light depth from disparity (Khoshelham & Elberink 2012): the sensor measures the
/// disparity d = fx b / z of the projected pattern in steps of 1/8 px, so depth comes in steps
/// that grow with z^2 (0.7 mm at 0.5 m, 2.9 mm at 1 m with b = 7.5 cm).
struct DisparityQuantisation {
  bool enabled = true;
  double step_px = 0.125;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, enabled, "", "depth is fx b / d with the disparity d rounded to step_px (b: projector_baseline)");
    ARA_PARAM(v, step_px, "px", "disparity resolution: 1/8 px for the Kinect and Xtion (Khoshelham & Elberink 2012)");
  }
};

/// Missing returns where too little of the pattern comes back: the signal is the surface's IR
/// reflectance (its albedo, 0-1) times the cosine of the incidence angle. Below weak_signal no
/// pixel returns, above full_signal every one does, linearly between. Grazing steel (bare steel,
/// albedo 0.37, is lost from 78 deg and wholly beyond 85 deg) and dark matte paint (a marker's black
/// cells lose half their returns at 45 deg) lose returns; Nguyen et al. 2012 find the sensor's
/// error growing steeply beyond 70 deg of incidence.
struct ReturnModel {
  bool enabled = true;
  double weak_signal = 0.03;
  double full_signal = 0.08;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, enabled, "", "");
    ARA_PARAM(v, weak_signal, "", "reflectance x cos(incidence) below which no pixel returns");
    ARA_PARAM(v, full_signal, "", "... above which every pixel returns; the probability is linear between");
  }
  /// Probability that a pixel with this signal returns a depth.
  double return_probability(double signal) const;
};

/// Mixed depths at depth discontinuities: the correlation window straddles the edge, so a pixel
/// next to a jump reports a depth between the two surfaces (a "flying pixel" on the ray).
struct FlyingPixels {
  double probability = 0.5;
  double min_jump = 0.02;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, probability, "", "chance that a pixel beside a depth jump reports a depth between the two surfaces; 0 disables");
    ARA_PARAM(v, min_jump, "m", "a 4-neighbour's depth differing by more than this makes a jump");
  }
};

/// The camera's mount as calibrated differs from the true one by a fixed error per run: this
/// translation and rotation, each about a random axis drawn from the run's seed.
struct MountError {
  double translation = 0.003;
  double rotation_deg = 0.3;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, translation, "m", "length of the per-run mount calibration error (random direction)");
    ARA_PARAM(v, rotation_deg, "deg", "angle of the per-run mount calibration error (random axis)");
  }
};

struct CameraModel {
  core::CameraIntrinsics intrinsics;
  DepthNoise noise;
  double projector_baseline = 0.075;
  DisparityQuantisation disparity;
  ReturnModel returns;
  bool shadows = true;
  FlyingPixels flying_pixels;
  double min_range = 0.4;
  double max_range = 3.5;
  double dropout = 0.01;
  MountError mount_error;

  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, intrinsics, "", "");
    ARA_PARAM(v, noise, "", "");
    ARA_PARAM(v, projector_baseline, "m",
              "IR projector's offset along the optical x axis (negative: -x); disparity and shadows follow from it");
    ARA_PARAM(v, disparity, "", "disparity quantisation");
    ARA_PARAM(v, returns, "", "missing returns on dark or grazing surfaces");
    ARA_PARAM(v, shadows, "", "pixels the projector cannot light (behind an edge, seen from the projector) are NaN");
    ARA_PARAM(v, flying_pixels, "", "");
    ARA_PARAM(v, min_range, "m", "depth (optical z) below which pixels are invalid");
    ARA_PARAM(v, max_range, "m", "depth above which pixels are invalid");
    ARA_PARAM(v, dropout, "", "probability that a valid pixel is reported NaN anyway, [0, 1)");
    ARA_PARAM(v, mount_error, "",
              "applied by the simulations and evaluations that place the camera on a robot, not by the renderer");
  }

  /// The ideal model the project measured on before these effects: depth noise only.
  static CameraModel ideal();
  /// This model with the realistic effects off (disparity, returns, shadows, flying pixels,
  /// dropout, mount error): its intrinsics, noise and range stay.
  CameraModel without_sensor_effects() const;
  /// The mount error of one run: T_base_camera_true = T_base_camera_calibrated * mount_error_of(seed).
  Eigen::Isometry3d mount_error_of(std::uint64_t run_seed) const;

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
/// The albedos the renderer paints (RGB, 0-255, at a mid tone): rust red-brown, paint grey. A
/// data generator that repaints a view (domain randomisation) reads the shading against them.
inline constexpr double kRustAlbedo[3] = {150, 72, 30};
inline constexpr double kPaintAlbedo[3] = {118, 124, 130};

struct RgbdFrame {
  core::Cloud cloud;                 // organised, optical frame, NaN where invalid
  core::RgbImage rgb;                // shaded colour image of the same pixels
  std::vector<std::uint16_t> label;  // per pixel, see kDefectBit; set wherever steel is hit
  std::vector<float> true_depth;     // per pixel, the exact optical depth of the hit before any sensor effect; NaN: nothing hit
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
