#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/inspection/dataset.hpp"
#include "ara/inspection/defect_map.hpp"
#include "ara/inspection/metrics.hpp"
#include "ara/inspection/segnet.hpp"
#include "ara/inspection/train.hpp"

using namespace ara;
using inspection::Mask;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("ara_test_inspection_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Grey steel with red-brown squares; the mask is exactly the squares. Learnable by construction.
inspection::SegSample squares(std::mt19937_64& rng, int w, int h, const std::string& name) {
  inspection::SegSample s{name, core::RgbImage(w, h), Mask(w, h)};
  std::uniform_int_distribution<int> pos(0, std::max(w, h)), size(6, 16), grain(-6, 6);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      std::uint8_t* px = s.image.px(u, v);
      px[0] = static_cast<std::uint8_t>(120 + grain(rng)), px[1] = static_cast<std::uint8_t>(124 + grain(rng)),
      px[2] = static_cast<std::uint8_t>(130 + grain(rng));
    }
  for (int k = 0; k < 3; ++k) {
    const int u0 = pos(rng) % w, v0 = pos(rng) % h, a = size(rng), b = size(rng);
    for (int v = v0; v < std::min(h, v0 + b); ++v)
      for (int u = u0; u < std::min(w, u0 + a); ++u) {
        std::uint8_t* px = s.image.px(u, v);
        px[0] = 150, px[1] = 72, px[2] = 30;
        s.mask.at(u, v) = 255;
      }
  }
  return s;
}

std::vector<inspection::SegSample> squares_set(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<inspection::SegSample> out;
  for (int i = 0; i < n; ++i) out.push_back(squares(rng, 64, 48, "sq" + std::to_string(i)));
  return out;
}

inspection::SegNetConfig small_net() {
  inspection::SegNetConfig c;
  c.widths = {4, 8, 8, 8, 8};
  c.kernel = 3;
  return c;
}

struct Threads {
  Threads() { inspection::set_inference_threads(1); }
} one_thread;
}  // namespace

TEST(SegNet, OutputMatchesAnyInputSizeAfterPaddingAndCropping) {
  const inspection::Segmenter net(small_net(), 1);
  for (auto [w, h] : {std::pair{320, 240}, std::pair{37, 5}, std::pair{64, 64}, std::pair{1, 1}}) {
    const core::RgbImage im(w, h);
    const std::vector<float> p = net.probability(im);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(w) * h);
    for (float x : p) ASSERT_TRUE(x >= 0 && x <= 1);
    const Mask m = net.segment(im);
    EXPECT_EQ(m.width, w);
    EXPECT_EQ(m.height, h);
  }
}

TEST(SegNet, ParameterCountIsThePapersLayout) {
  // Five 7x7 encoders, five 7x7 decoders (with skips: decoder k also takes encoder 6-k's channels),
  // batch norm (scale and shift) after each, a 1x1 classifier with a bias.
  inspection::SegNetConfig c;
  const std::array<int, 5> w = c.widths;
  std::size_t n = 0;
  int in = 3;
  for (int i = 0; i < 5; ++i) n += 49 * in * w[i] + 2 * w[i], in = w[i];
  for (int i = 0; i < 5; ++i) {
    const int out = w[std::max(0, 3 - i)];
    n += 49 * (in + w[4 - i]) * out + 2 * out, in = out;
  }
  n += in + 1;
  EXPECT_EQ(inspection::Segmenter(c).parameter_count(), n);
  c.skips = false;
  EXPECT_LT(inspection::Segmenter(c).parameter_count(), n);
}

TEST(SegNet, BadConfigurationsAreNamed) {
  inspection::SegNetConfig c;
  c.kernel = 4;
  EXPECT_THROW(c.validate(), core::ParameterError);
  c = {};
  c.widths[2] = 0;
  try {
    c.validate();
    FAIL();
  } catch (const core::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("widths[2]"), std::string::npos) << e.what();
  }
}

// Found by fuzz/fuzz_model_header (docs/fuzzing.md): header values that were truncated or reinterpreted.
TEST(ModelHeader, RoundTripsAndRejectsWhatTheNetworkCannotHold) {
  const inspection::SegNetConfig c = small_net();
  EXPECT_EQ(inspection::config_from_header(inspection::header_of(c), "m.pt"), c);
  auto message = [](const inspection::ModelHeader& h) {
    try {
      inspection::config_from_header(h, "m.pt");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  inspection::ModelHeader wide = inspection::header_of(c);
  (*wide.widths)[4] = 0x4400000080;  // was read as 128
  EXPECT_NE(message(wide).find("segnet.widths[4] = 292057776256 is out of range"), std::string::npos) << message(wide);
  inspection::ModelHeader skips = inspection::header_of(c);
  skips.skips = std::vector<std::int64_t>{2};  // was read as true
  EXPECT_NE(message(skips).find("segnet.skips = 2 is not 0 or 1"), std::string::npos) << message(skips);
  inspection::ModelHeader none = inspection::header_of(c);
  none.kernel.reset();
  EXPECT_NE(message(none).find("no ara_segnet header"), std::string::npos) << message(none);
}

TEST(SegNet, SaveLoadRoundTripAndMismatchedFilesAreClearErrors) {
  const fs::path dir = temp_dir("model");
  const inspection::Segmenter a(small_net(), 3);
  a.save((dir / "m.pt").string());
  const inspection::Segmenter b = inspection::Segmenter::load((dir / "m.pt").string());
  EXPECT_EQ(b.config(), a.config());
  std::mt19937_64 rng(1);
  const auto im = squares(rng, 50, 30, "x").image;
  EXPECT_EQ(a.probability(im), b.probability(im));

  EXPECT_THROW(inspection::Segmenter::load((dir / "missing.pt").string()), core::InputError);
  std::ofstream(dir / "text.pt") << "not a model\n";
  EXPECT_THROW(inspection::Segmenter::load((dir / "text.pt").string()), core::InputError);
}

TEST(Dataset, ReadsPairsAndNamesEveryKindOfBadInput) {
  const fs::path dir = temp_dir("data");
  const auto set = squares_set(3, 5);
  for (const auto& s : set) inspection::write_seg_sample(dir.string(), s);
  const auto back = inspection::read_seg_dataset(dir.string());
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].name, set[i].name);
    EXPECT_EQ(back[i].image.data, set[i].image.data);
    EXPECT_EQ(back[i].mask.data, set[i].mask.data);
  }
  auto error_of = [&] {
    try {
      inspection::read_seg_dataset(dir.string());
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  fs::rename(dir / "masks" / "sq1.png", dir / "sq1.png");
  EXPECT_NE(error_of().find("image without a mask"), std::string::npos) << error_of();
  fs::rename(dir / "sq1.png", dir / "masks" / "sq1.png");
  fs::copy_file(dir / "masks" / "sq1.png", dir / "masks" / "extra.png");
  EXPECT_NE(error_of().find("mask without an image"), std::string::npos) << error_of();
  fs::remove(dir / "masks" / "extra.png");
  inspection::write_mask_png((dir / "masks" / "sq2.png").string(), Mask(10, 10));
  EXPECT_NE(error_of().find("mask is 10x10 but its image is 64x48"), std::string::npos) << error_of();
  std::ofstream(dir / "masks" / "sq2.png") << "garbage";
  EXPECT_NE(error_of().find("unreadable"), std::string::npos) << error_of();
  EXPECT_THROW(inspection::read_seg_dataset((dir / "nowhere").string()), core::InputError);
  const fs::path empty = temp_dir("empty");
  fs::create_directories(empty / "images"), fs::create_directories(empty / "masks");
  EXPECT_THROW(inspection::read_seg_dataset(empty.string()), core::InputError);
}

TEST(Dataset, AugmentationKeepsImageAndMaskAligned) {
  const auto set = squares_set(4, 9);
  inspection::AugmentParams a;
  a.crop_width = 40, a.crop_height = 32;
  a.noise = 0;  // photometric changes keep red red; geometry must keep it under the mask
  std::mt19937_64 rng(2);
  for (int k = 0; k < 40; ++k) {
    const inspection::SegSample s = inspection::augment(set[k % 4], a, rng);
    ASSERT_EQ(s.image.width, 40);
    ASSERT_EQ(s.mask.height, 32);
    for (int v = 0; v < 32; ++v)
      for (int u = 0; u < 40; ++u) {
        const std::uint8_t* px = s.image.px(u, v);
        ASSERT_EQ(px[0] > px[2] + 30, s.mask.at(u, v) == 255) << k << " " << u << " " << v;
      }
  }
}

TEST(Metrics, KnownCounts) {
  Mask p(4, 1), t(4, 1);
  p.data = {255, 255, 0, 0};
  t.data = {255, 0, 255, 0};
  inspection::SegCounts c;
  c.add(p, t);
  EXPECT_EQ(c.tp, 1u);
  EXPECT_EQ(c.fp, 1u);
  EXPECT_EQ(c.fn, 1u);
  EXPECT_EQ(c.tn, 1u);
  EXPECT_DOUBLE_EQ(c.iou(), 1.0 / 3);
  EXPECT_DOUBLE_EQ(c.f1(), 0.5);
  EXPECT_DOUBLE_EQ(c.precision(), 0.5);
  EXPECT_THROW(c.add(Mask(2, 2), t), core::InputError);
}

TEST(Training, LearnsAKnownTaskDeterministicallyAndResumesExactly) {
  const auto data = squares_set(24, 11);
  inspection::TrainParams p;
  p.net = small_net();
  p.learning_rate = 3e-3;
  p.batch = 4;
  p.epochs = 2;
  p.augment.crop_width = 64, p.augment.crop_height = 48;
  p.validation_fraction = 0.25;
  const fs::path dir = temp_dir("train");
  p.checkpoint = (dir / "a.ckpt").string();
  const inspection::TrainResult a = inspection::train_segmenter(data, p);
  p.checkpoint = (dir / "b.ckpt").string();
  const inspection::TrainResult b = inspection::train_segmenter(data, p);
  ASSERT_EQ(a.epochs.size(), 2u);
  for (int e = 0; e < 2; ++e) EXPECT_EQ(a.epochs[e].loss, b.epochs[e].loss) << "same seed, same losses";
  EXPECT_EQ(a.train_images, 18u);
  EXPECT_EQ(a.validation_images, 6u);

  // Resume for 6 more epochs == 8 epochs straight.
  inspection::TrainParams r = p;
  r.resume = (dir / "a.ckpt").string();
  r.epochs = 6;
  r.checkpoint = (dir / "r.ckpt").string();
  const inspection::TrainResult resumed = inspection::train_segmenter(data, r);
  inspection::TrainParams s = p;
  s.epochs = 8;
  s.checkpoint = (dir / "s.ckpt").string();
  const inspection::TrainResult straight = inspection::train_segmenter(data, s);
  ASSERT_EQ(resumed.epochs.size(), 6u);
  EXPECT_EQ(resumed.epochs.front().epoch, 3);
  for (int e = 0; e < 6; ++e) EXPECT_EQ(resumed.epochs[e].loss, straight.epochs[e + 2].loss) << e;
  EXPECT_EQ(resumed.best_epoch, straight.best_epoch);

  // It learned: the held-out squares are found (the task is separable by colour).
  const inspection::SegEvaluation ev = inspection::evaluate(straight.model, squares_set(8, 99));
  EXPECT_GT(ev.iou, 0.8) << "precision " << ev.precision << " recall " << ev.recall;
  // A checkpoint is a model file too; a model is not a checkpoint.
  EXPECT_NO_THROW(inspection::Segmenter::load(s.checkpoint));
  straight.model.save((dir / "model.pt").string());
  inspection::TrainParams bad = p;
  bad.resume = (dir / "model.pt").string();
  EXPECT_THROW(inspection::train_segmenter(data, bad), core::InputError);
  bad.resume = s.checkpoint;
  bad.seed = 2;
  EXPECT_THROW(inspection::train_segmenter(data, bad), core::InputError);
  EXPECT_THROW(inspection::train_segmenter({data[0]}, p), core::InputError);
}

namespace {
// A camera looking at the surface z = 0 of T_world_surface from `height`, and the mask it would
// see of "defect where surface x > 0" (ray-plane intersection per pixel).
struct PlaneView {
  core::CameraIntrinsics K;
  Eigen::Isometry3d T_world_camera;
  Mask mask;
};
PlaneView view_of(const Eigen::Isometry3d& T_world_surface, const Eigen::Vector2d& at, double height, double tilt) {
  PlaneView pv;
  pv.K.width = 160, pv.K.height = 120, pv.K.fx = pv.K.fy = 140, pv.K.cx = 79.5, pv.K.cy = 59.5;
  // Optical z = -surface z (looking down), tilted about the surface x axis.
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const Eigen::Isometry3d T_surface_camera =
      Eigen::Translation3d(at.x(), at.y() - height * std::tan(tilt), height) * Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()) * R;
  pv.T_world_camera = T_world_surface * T_surface_camera;
  pv.mask = Mask(pv.K.width, pv.K.height);
  for (int v = 0; v < pv.K.height; ++v)
    for (int u = 0; u < pv.K.width; ++u) {
      const Eigen::Vector3d d = T_surface_camera.linear() * pv.K.ray(u, v);
      const Eigen::Vector3d o = T_surface_camera.translation();
      const double s = -o.z() / d.z();
      if (s > 0 && (o + s * d).x() > 0) pv.mask.at(u, v) = 255;
    }
  return pv;
}
}  // namespace

TEST(DefectMap, ProjectsMasksOntoTheSurfaceExactly) {
  inspection::SurfaceGrid g;
  g.T_world_surface = Eigen::Translation3d(1, 2, 0.5) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  g.origin = {-0.2, -0.15};
  g.cell = 0.005;
  g.cols = 80, g.rows = 60;
  inspection::DefectMap map(g);
  for (double tilt : {0.0, 0.4}) {
    const PlaneView pv = view_of(g.T_world_surface, {0.0, 0.0}, 0.4, tilt);
    map.add(pv.mask, pv.K, pv.T_world_camera);
  }
  const auto cells = map.cells();
  int wrong = 0, seen = 0, boundary = 0;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const auto v = cells[static_cast<std::size_t>(r) * g.cols + c];
      if (v < 0) continue;
      ++seen;
      const double x = g.centre(c, r).x();
      if (std::abs(x) < 2 * g.cell) {
        ++boundary;
        continue;
      }
      wrong += (v == 1) != (x > 0);
    }
  EXPECT_GT(seen, g.cols * g.rows / 2);
  EXPECT_EQ(wrong, 0) << "off the x = 0 boundary every seen cell is right";
  EXPECT_NEAR(map.defect_fraction(), 0.5, 0.05);
  // From behind the surface nothing is added.
  inspection::DefectMap behind(g);
  PlaneView pv = view_of(g.T_world_surface, {0, 0}, 0.4, 0.0);
  pv.T_world_camera = g.T_world_surface * Eigen::Translation3d(0, 0, -0.8) * g.T_world_surface.inverse() * pv.T_world_camera;
  behind.add(pv.mask, pv.K, pv.T_world_camera);
  EXPECT_EQ(behind.seen_fraction(), 0.0);
  // The on-surface mask excludes pixels.
  inspection::DefectMap none(g);
  const PlaneView v0 = view_of(g.T_world_surface, {0, 0}, 0.4, 0.0);
  const Mask nothing(v0.K.width, v0.K.height);
  none.add(v0.mask, v0.K, v0.T_world_camera, &nothing);
  EXPECT_EQ(none.seen_fraction(), 0.0);
  EXPECT_THROW(none.add(Mask(3, 3), v0.K, v0.T_world_camera), core::InputError);
}

// Three frames of the x > 0 half: one whose pose is known to 1 mm, two registered 3 cm off along x
// and known to be that uncertain. Every vote alike, the two outvote the one on the band 0 < x < 3 cm;
// weighted by their poses' uncertainty, the one that knows where it looked wins.
TEST(DefectMap, VotesWeighByHowWellThePoseIsKnown) {
  inspection::SurfaceGrid g;
  g.T_world_surface = Eigen::Translation3d(0.3, -0.2, 0.1) * Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 1, 1).normalized());
  g.origin = {-0.2, -0.15};
  g.cell = 0.005;
  g.cols = 80, g.rows = 60;
  const PlaneView pv = view_of(g.T_world_surface, {0.0, 0.0}, 0.4, 0.0);
  const Eigen::Isometry3d off = g.T_world_surface * Eigen::Translation3d(0.03, 0, 0) * g.T_world_surface.inverse() * pv.T_world_camera;
  auto wrong_in_band = [&](bool weighted) {
    inspection::DefectMap map(g);
    const inspection::PoseUncertainty known{0.001, 0.0005}, unsure{0.03, 0.01};
    map.add(pv.mask, pv.K, pv.T_world_camera, nullptr, weighted ? known : inspection::PoseUncertainty{});
    for (int k = 0; k < 2; ++k) map.add(pv.mask, pv.K, off, nullptr, weighted ? unsure : inspection::PoseUncertainty{});
    const auto cells = map.cells();
    int wrong = 0, band = 0;
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) {
        const double x = g.centre(c, r).x();
        const auto v = cells[static_cast<std::size_t>(r) * g.cols + c];
        if (v < 0 || x < 2 * g.cell || x > 0.03 - 2 * g.cell) continue;
        ++band;
        wrong += v != 1;
      }
    EXPECT_GT(band, 100);
    return wrong;
  };
  EXPECT_GT(wrong_in_band(false), 100) << "every vote alike: the two mis-registered frames win the band";
  EXPECT_EQ(wrong_in_band(true), 0) << "weighted: the frame that knows its pose wins";
  inspection::DefectMap map(g);
  EXPECT_THROW(map.add(pv.mask, pv.K, pv.T_world_camera, nullptr, {-0.001, 0.0}), core::InputError);
  EXPECT_THROW(map.add(pv.mask, pv.K, pv.T_world_camera, nullptr, {0.0, std::nan("")}), core::InputError);
}
