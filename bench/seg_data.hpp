#pragma once
// Synthetic data for the inspection CNN from the world's corroded steel, its inference benchmark,
// and defect maps of a world's members compared with the ground truth.
#include <cstdint>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "ara/core/camera.hpp"
#include "ara/inspection/dataset.hpp"
#include "ara/inspection/segnet.hpp"
#include "ara/world/world.hpp"
#include "seg_appearance.hpp"

namespace ara::bench {

/// The camera of the data sets and the benchmark: the Xtion's colour camera at 320 x 240.
core::CameraIntrinsics inspection_intrinsics();

struct SegDataOptions {
  int count = 600;
  std::uint64_t seed = 1;
  SegAppearance appearance = SegAppearance::rendered;
};

/// One rendered view of a random corroded scene (a plate, sometimes a second member across it,
/// bolt holes or an ArUco decal), from 0.3-0.9 m at up to 55 deg off the normal, under a random lighting
/// (gain, white balance, gamma, head-lamp fall-off); the mask is the renderer's exact label. With
/// an appearance other than `rendered`, repainted in that style (seg_appearance.hpp) before the
/// lighting: the same rng gives the same scene, view and mask in every appearance.
inspection::SegSample render_seg_sample(std::mt19937_64& rng, const std::string& name, SegAppearance appearance = SegAppearance::rendered);

/// Writes `count` samples to DIR/images and DIR/masks; returns {"images", "defect_fraction", "seed"}.
nlohmann::json generate_seg_dataset(const std::string& dir, const SegDataOptions& options);

struct SegBenchOptions {
  std::string model;   // model file; empty: a network of the default widths with fresh weights
  int frames = 20;
  int threads = 0;     // 0: one per hardware thread
};
/// Median inference time per 320 x 240 image: {"median_ms", "threads", "width", "height", ...}.
nlohmann::json bench_segment(const SegBenchOptions& options);

struct DefectMapOptions {
  double cell = 0.002;      // m (the world's texel; the image's pixel is 1.6 mm at 0.45 m)
  double distance = 0.45;   // m, camera above the surface
  double overlap = 0.2;     // of the image footprint between neighbouring views
  std::uint64_t seed = 1;   // camera noise
  std::string out_dir;      // PNGs of each member's map and truth when not empty
  bool oracle = false;      // map the renderer's true masks instead of the CNN's (the projection's own error)
};
/// Views over every corroded or not member's top face (a lawnmower of views at `distance`, looking
/// along the normal), segmented and merged into a map per member; per member: the map's IoU and
/// accuracy against the true corrosion on the seen cells, the estimated and true corroded fractions.
nlohmann::json defect_maps(const world::World& world, const inspection::Segmenter& model, const DefectMapOptions& options);

}  // namespace ara::bench
