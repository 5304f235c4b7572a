// The inspection verbs: ara make-seg-data, train, eval-seg, segment, defect-map and bench segment.
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/inspection/dataset.hpp"
#include "ara/inspection/train.hpp"
#include "cli.hpp"
#include "seg_data.hpp"

namespace ara::app {
void add_threads_option(CLI::App& cmd, int& threads) {
  cmd.add_option("--threads", threads, "CPU threads (0: one per hardware thread)")->capture_default_str()->check(CLI::Range(0, 256));
}

namespace {
// ara make-seg-data
void add_make_seg_data_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct DataArgs {
    std::string out;
    std::string appearance = "rendered";
    bench::SegDataOptions o;
  };
  auto d = std::make_shared<DataArgs>();
  CLI::App* make = app.add_subcommand("make-seg-data", "render a synthetic segmentation set (images/ and masks/) of corroded steel");
  make->add_option("--out", d->out, "output directory")->required();
  make->add_option("--count", d->o.count, "images")->capture_default_str()->check(CLI::Range(1, 1000000));
  make->add_option("--seed", d->o.seed, "scene, view and lighting seed")->capture_default_str();
  make->add_option("--appearance", d->appearance, "rendered (the renderer's colours), randomised (the training style of domain randomisation) or held_out (a style with other statistics)")
      ->capture_default_str()
      ->check(CLI::IsMember({"rendered", "randomised", "held_out"}));
  make->callback([d, &out, &run] {
    run = [d, &out] {
      d->o.appearance = bench::seg_appearance_from(d->appearance);
      const nlohmann::json r = bench::generate_seg_dataset(d->out, d->o);
      out.emit(r, fmt::format("{} images of {}x{} in {} (defect pixels {:.1f} %)", d->o.count, bench::inspection_intrinsics().width,
                              bench::inspection_intrinsics().height, d->out, 100 * r["defect_fraction"].get<double>()));
    };
  });
}

// ara train
void add_train_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct TrainArgs {
    std::string data, out, checkpoint;
    int width = 8, threads = 0;
    bool no_skips = false;
    std::vector<int> crop;
    inspection::TrainParams p;
  };
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand("train", "train the segmentation CNN (Adam) on DIR/images and DIR/masks");
  train->add_option("--data", t->data, "training set directory")->required();
  train->add_option("--epochs", t->p.epochs, "epochs")->capture_default_str()->check(CLI::Range(1, 100000));
  train->add_option("--lr", t->p.learning_rate, "Adam's learning rate")->capture_default_str();
  train->add_option("--batch", t->p.batch, "crops per step")->capture_default_str()->check(CLI::Range(1, 4096));
  train->add_option("--width", t->width, "channels of the first encoder C (widths C, 2C, 4C, 4C, 4C)")->capture_default_str()->check(CLI::Range(1, 128));
  train->add_flag("--no-skips", t->no_skips, "the paper's network exactly: no encoder features in the decoders");
  train->add_option("--crop", t->crop, "training crop size W H (px)")->expected(2);
  train->add_option("--out", t->out, "model file to write (the best validation epoch)")->required();
  train->add_option("--checkpoint", t->checkpoint, "checkpoint written after every epoch (default: OUT.ckpt)");
  train->add_option("--seed", t->p.seed, "weights, split, shuffling and augmentation")->capture_default_str();
  train->add_option("--resume", t->p.resume, "continue from a checkpoint");
  train->add_option("--val-fraction", t->p.validation_fraction, "share held out for validation")->capture_default_str();
  add_threads_option(*train, t->threads);
  train->callback([t, train, &out, &run] {
    run = [t, train, &out] {
      // The configuration's inspection.train, and over it what the command line gives.
      inspection::TrainParams p = config().inspection.train;
      const auto given = [&](const char* option) { return train->count(option) > 0; };
      if (given("--epochs")) p.epochs = t->p.epochs;
      if (given("--lr")) p.learning_rate = t->p.learning_rate;
      if (given("--batch")) p.batch = t->p.batch;
      if (given("--seed")) p.seed = t->p.seed;
      if (given("--resume")) p.resume = t->p.resume;
      if (given("--val-fraction")) p.validation_fraction = t->p.validation_fraction;
      if (given("--width")) p.net.widths = {t->width, 2 * t->width, 4 * t->width, 4 * t->width, 4 * t->width};
      if (t->no_skips) p.net.skips = false;
      if (!t->crop.empty()) p.augment.crop_width = t->crop[0], p.augment.crop_height = t->crop[1];
      t->p = p;
      t->p.checkpoint = t->checkpoint.empty() ? t->out + ".ckpt" : t->checkpoint;
      const int threads = inspection::set_inference_threads(t->threads);
      const std::vector<inspection::SegSample> data = inspection::read_seg_dataset(t->data);
      const bool tty = isatty(STDERR_FILENO);
      inspection::TrainCallbacks cb;
      const int last = t->p.epochs;
      int first = 0;
      cb.on_step = [&](int epoch, int step, int steps, double loss) {
        if (!tty) return;
        if (first == 0) first = epoch;
        const int bar = 30 * step / steps;
        std::cerr << fmt::format("\repoch {:3}/{} [{}{}] {}/{} loss {:.4f}", epoch, first + last - 1, std::string(bar, '#'),
                                 std::string(30 - bar, '.'), step, steps, loss)
                  << std::flush;
      };
      cb.on_epoch = [&](const inspection::EpochReport& r) {
        std::cerr << fmt::format("{}epoch {:3}: loss {:.4f}, validation IoU {:.4f}, {:.1f} s\n", tty ? "\r\033[K" : "", r.epoch, r.loss,
                                 r.validation_iou, r.seconds);
      };
      const inspection::TrainResult r = inspection::train_segmenter(data, t->p, cb);
      r.model.save(t->out);
      nlohmann::json epochs = nlohmann::json::array();
      for (const auto& e : r.epochs) epochs.push_back({{"epoch", e.epoch}, {"loss", e.loss}, {"validation_iou", e.validation_iou}, {"seconds", e.seconds}});
      const double best = std::max_element(r.epochs.begin(), r.epochs.end(), [](auto& a, auto& b) { return a.validation_iou < b.validation_iou; })->validation_iou;
      const nlohmann::json j = {{"model", t->out},
                                {"checkpoint", t->p.checkpoint},
                                {"best_epoch", r.best_epoch},
                                {"train_images", r.train_images},
                                {"validation_images", r.validation_images},
                                {"parameters", r.model.parameter_count()},
                                {"threads", threads},
                                {"epochs", epochs}};
      out.emit(j, fmt::format("trained {} epochs on {} images ({} held out): best validation IoU {:.4f} this run (epoch {}) -> {}",
                              r.epochs.size(), r.train_images, r.validation_images, best, r.best_epoch, t->out));
    };
  });
}

// ara eval-seg
void add_eval_seg_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct EvalArgs {
    std::string data;
    DataFile model{kSegModel};
    int threads = 0;
  };
  auto e = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand("eval-seg", "score a segmentation model on DIR/images and DIR/masks (defect class)");
  add_data_option(*eval, "--model", e->model, "model file");
  eval->add_option("--data", e->data, "data set directory")->required();
  add_threads_option(*eval, e->threads);
  eval->callback([e, &out, &run] {
    run = [e, &out] {
      inspection::set_inference_threads(e->threads);
      const inspection::Segmenter model = inspection::Segmenter::load(e->model.path());
      const inspection::SegEvaluation r = inspection::evaluate(model, inspection::read_seg_dataset(e->data));
      out.emit({{"iou", r.iou}, {"f1", r.f1}, {"precision", r.precision}, {"recall", r.recall}, {"images", r.images}, {"median_ms", r.median_ms}},
               fmt::format("{} images: IoU {:.4f}, F1 {:.4f}, precision {:.4f}, recall {:.4f} (defect class)", r.images, r.iou, r.f1,
                           r.precision, r.recall));
    };
  });
}

// ara segment
void add_segment_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct SegArgs {
    std::vector<std::string> images;
    DataFile model{kSegModel};
    std::string out;
    bool overlay = false;
    double threshold = 0.5;
    int threads = 0;
  };
  auto s = std::make_shared<SegArgs>();
  CLI::App* seg = app.add_subcommand("segment", "segment images into defect and healthy steel: writes OUT/NAME_mask.png");
  seg->add_option("images", s->images, "colour images (PNG/JPEG)")->required();
  add_data_option(*seg, "--model", s->model, "model file");
  seg->add_option("--out", s->out, "output directory")->required();
  seg->add_flag("--overlay", s->overlay, "also write OUT/NAME_overlay.png");
  seg->add_option("--threshold", s->threshold, "defect probability threshold")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  add_threads_option(*seg, s->threads);
  seg->callback([s, &out, &run] {
    run = [s, &out] {
      inspection::set_inference_threads(s->threads);
      const inspection::Segmenter model = inspection::Segmenter::load(s->model.path());
      std::error_code ec;
      std::filesystem::create_directories(s->out, ec);
      if (ec) throw core::InputError(fmt::format("{}: cannot create the output directory: {}", s->out, ec.message()));
      nlohmann::json files = nlohmann::json::array();
      for (const auto& path : s->images) {
        const core::RgbImage im = core::read_rgb(path);
        const inspection::Mask m = model.segment(im, s->threshold);
        const std::string stem = (std::filesystem::path(s->out) / std::filesystem::path(path).stem()).string();
        inspection::write_mask_png(stem + "_mask.png", m);
        if (s->overlay) core::write_png(stem + "_overlay.png", inspection::overlay(im, m));
        const double defect = static_cast<double>(std::count(m.data.begin(), m.data.end(), 255)) / static_cast<double>(m.data.size());
        files.push_back({{"image", path}, {"mask", stem + "_mask.png"}, {"defect_fraction", defect}});
      }
      out.emit({{"images", files}}, fmt::format("segmented {} image(s) -> {}", s->images.size(), s->out));
    };
  });
}

// ara defect-map
void add_defect_map_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct MapArgs {
    std::string world;
    DataFile model{kSegModel};
    bench::DefectMapOptions o;
    int threads = 0;
  };
  auto m = std::make_shared<MapArgs>();
  CLI::App* map = app.add_subcommand("defect-map", "inspect every member of a world: corrosion map per member vs the ground truth");
  map->add_option("--world", m->world, "world file (YAML)")->required();
  add_data_option(*map, "--model", m->model, "model file");
  map->add_option("--out", m->o.out_dir, "directory for MEMBER_map.png and MEMBER_truth.png");
  map->add_option("--cell", m->o.cell, "map cell (m)")->capture_default_str()->check(CLI::Range(0.001, 0.1));
  map->add_option("--distance", m->o.distance, "camera distance from the surface (m)")->capture_default_str()->check(CLI::Range(0.2, 2.0));
  map->add_option("--seed", m->o.seed, "camera noise seed")->capture_default_str();
  map->add_flag("--oracle", m->o.oracle, "map the renderer's true masks (the projection's error alone)");
  add_threads_option(*map, m->threads);
  map->callback([m, &out, &run] {
    run = [m, &out] {
      inspection::set_inference_threads(m->threads);
      const inspection::Segmenter model = inspection::Segmenter::load(m->model.path());
      const nlohmann::json r = bench::defect_maps(world::load_world(m->world), model, m->o);
      std::string human;
      for (const auto& x : r["members"])
        human += fmt::format("{}: {} views, seen {:.0f} %, map IoU {}, corroded {:.1f} % of the seen part (true {:.1f} % there, {:.1f} % of the face)\n",
                             x["member"].get<std::string>(), x["views"].get<int>(), 100 * x["seen_fraction"].get<double>(),
                             x["iou"].is_null() ? "-" : fmt::format("{:.3f}", x["iou"].get<double>()), 100 * x["estimated_fraction"].get<double>(),
                             100 * x["true_fraction_seen"].get<double>(), 100 * x["true_fraction"].get<double>());
      out.emit(r, human);
    };
  });
}

// ara bench segment (the bench verb is registered before this one)
void add_bench_segment_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  auto b = std::make_shared<bench::SegBenchOptions>();
  auto bmodel = std::make_shared<DataFile>(kSegModel);
  CLI::App* bench = app.get_subcommand("bench")->add_subcommand("segment", "median inference time per 320x240 image with the shipped model");
  add_data_option(*bench, "--model", *bmodel, "model file");
  bench->add_option("--frames", b->frames, "timed images")->capture_default_str()->check(CLI::Range(1, 100000));
  add_threads_option(*bench, b->threads);
  bench->callback([b, bmodel, &out, &run] {
    run = [b, bmodel, &out] {
      b->model = bmodel->path();
      const nlohmann::json r = bench::bench_segment(*b);
      out.emit(r, fmt::format("segment: median {:.1f} ms per {}x{} image ({:.1f} images/s), {} threads, {} parameters ({})",
                              r["median_ms"].get<double>(), r["width"].get<int>(), r["height"].get<int>(), r["images_per_s"].get<double>(),
                              r["threads"].get<int>(), r["parameters"].get<std::size_t>(), r["cpu"].get<std::string>()));
    };
  });
}

}  // namespace

void add_inspection_verbs(CLI::App& app, Output& out, std::function<void()>& run) {
  add_make_seg_data_verb(app, out, run);
  add_train_verb(app, out, run);
  add_eval_seg_verb(app, out, run);
  add_segment_verb(app, out, run);
  add_defect_map_verb(app, out, run);
  add_bench_segment_verb(app, out, run);
}

}  // namespace ara::app
