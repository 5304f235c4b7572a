// ara bench <what>: benchmarks, printed side by side with their baselines where one exists.
#include <fmt/format.h>

#include "ara/core/data_dir.hpp"
#include "cli.hpp"
#include "ara/perception/switching.hpp"
#include "control_bench.hpp"
#include "ik_bench.hpp"
#include "jump_bench.hpp"
#include "perception_bench.hpp"
#include "render_bench.hpp"
#include "sim_bench.hpp"

namespace ara::app {

namespace {
void add_bench_render(CLI::App* bench, Output& out, std::function<void()>& run) {
  auto opts = std::make_shared<bench::RenderBenchOptions>();
  CLI::App* render = bench->add_subcommand("render", "median time to render one 640x480 RGB-D frame on one core, the realistic and the ideal sensor model");
  render->add_option("--members", opts->members, "plate members in the benchmark world")->capture_default_str()->check(CLI::Range(1, 5000));
  render->add_option("--frames", opts->frames, "frames to time")->capture_default_str()->check(CLI::Range(1, 100000));
  render->add_option("--seed", opts->seed, "world and noise seed")->capture_default_str();
  render->callback([opts, &out, &run] {
    run = [opts, &out] {
      const nlohmann::json r = bench::bench_render(*opts);
      out.emit(r, fmt::format("render: median {:.2f} ms/frame with the realistic sensor model, {:.2f} ms ideal ({:.2f}x), over {} frames "
                              "({} members, {} triangles, 1 thread, {})",
                              r["median_ms"].get<double>(), r["ideal_median_ms"].get<double>(), r["realistic_over_ideal"].get<double>(),
                              r["frames"].get<int>(), r["members"].get<int>(), r["triangles"].get<int>(), r["cpu"].get<std::string>()));
    };
  });
}

void add_bench_perception(CLI::App* bench, Output& out, std::function<void()>& run) {
  auto popts = std::make_shared<bench::PerceptionBenchOptions>();
  auto probot = std::make_shared<DataFile>(kRobotFacts);
  CLI::App* perception = bench->add_subcommand("perception", "ours vs the PCL pipeline on the same 640x480 frames, one core");
  perception->add_option("--seed", popts->seed, "scene and noise seed")->capture_default_str();
  perception->add_option("--frames", popts->frames, "frames from the scene suite")->capture_default_str()->check(CLI::Range(1, 1000));
  perception->add_option("--repeats", popts->repeats, "timed runs per frame")->capture_default_str()->check(CLI::Range(1, 1000));
  add_data_option(*perception, "--robot", *probot, "robot facts: the camera mount (YAML)");
  perception->callback([popts, probot, &out, &run] {
    run = [popts, probot, &out] {
      popts->robot_yaml = probot->path();
      popts->params = config().perception;
      const nlohmann::json r = bench::bench_perception(*popts);
      std::string human = fmt::format("perception, {} frames x {} runs, one thread (OpenCV {}, OpenMP {}), {}; medians:\n", r["frames"].get<int>(),
                                      r["runs_per_frame"].get<int>(), r["threads"]["opencv"].get<int>(), r["threads"]["openmp"].get<int>(),
                                      r["cpu"].get<std::string>());
      for (const auto& row : r["rows"])
        human += fmt::format("  pixel stride {} ({} pixels): PCL PassThrough+VoxelGrid+SACSegmentation {:.2f} ms, ours {:.2f} ms (ratio {:.1f}x); "
                             "our whole decision {:.2f} ms\n",
                             row["pixel_stride"].get<int>(), row["pixels_per_frame"].get<int>(), row["pcl_ms"].get<double>(),
                             row["ours_ms"].get<double>(), row["ratio"].get<double>(), row["ours_total_ms"].get<double>());
      out.emit(r, human);
    };
  });
}

void add_bench_sim(CLI::App* bench, Output& out, std::function<void()>& run) {
  auto sopts = std::make_shared<bench::SimBenchOptions>();
  auto surdf = std::make_shared<DataFile>(kRobotModel);
  auto srobot = std::make_shared<DataFile>(kRobotFacts);
  CLI::App* simb = bench->add_subcommand("sim", "real-time factor of the MuJoCo robot, physics alone and with the camera, one core");
  simb->add_option("--repeats", sopts->repeats, "runs of each workload")->capture_default_str()->check(CLI::Range(1, 100));
  simb->add_option("--camera-rate", sopts->camera_rate_hz, "frames per simulated second")->capture_default_str()->check(CLI::Range(0.1, 100.0));
  simb->add_option("--seed", sopts->seed, "noise and planner seed")->capture_default_str();
  add_data_option(*simb, "--urdf", *surdf, "robot model");
  add_data_option(*simb, "--robot", *srobot, "robot facts");
  simb->callback([sopts, surdf, srobot, &out, &run] {
    run = [sopts, surdf, srobot, &out] {
      sopts->urdf = surdf->path();
      sopts->robot_yaml = srobot->path();
      sopts->two_slabs = core::data_path("worlds/two_slabs.yaml");
      const nlohmann::json r = bench::bench_sim(*sopts);
      std::string human = fmt::format("sim, {} runs each, timestep {} s, camera at {} Hz, one thread, {}; median real-time factors:\n",
                                      r["repeats"].get<int>(), r["timestep_s"].get<double>(), r["camera_rate_hz"].get<double>(),
                                      r["cpu"].get<std::string>());
      for (const auto& w : r["workloads"])
        human += fmt::format("  {} ({}, {:.1f} s simulated): physics {:.1f}x, with the camera {:.1f}x ({} frames)\n", w["name"].get<std::string>(),
                             w["status"].get<std::string>(), w["sim_time_s"].get<double>(), w["physics_rtf"].get<double>(),
                             w["camera_rtf"].get<double>(), w["frames"].get<int>());
      out.emit(r, human);
    };
  });
}

void add_bench_control(CLI::App* bench, Output& out, std::function<void()>& run) {
  auto cseed = std::make_shared<std::uint64_t>(1);
  CLI::App* ctl = bench->add_subcommand("control", "tracking on every path with both laws, magnet transitions and faults, step cost");
  ctl->add_option("--seed", *cseed, "noise seed")->capture_default_str();
  ctl->callback([cseed, &out, &run] {
    run = [cseed, &out] {
      const nlohmann::json r = bench::bench_control(*cseed);
      std::string human = fmt::format("control, seed {}:\n", *cseed);
      for (const auto& t : r["tracking"])
        human += fmt::format("  {:10} {:10} cross-track RMS {:.2f} mm max {:.2f} mm, heading RMS {:.2f} deg, {:.1f} s\n",
                             t["path"].get<std::string>(), t["controller"].get<std::string>(), t["rms_mm"].get<double>(),
                             t["max_mm"].get<double>(), t["heading_rms_deg"].get<double>(), t["time_s"].get<double>());
      if (r.contains("magnet")) human += "  magnet: " + r["magnet"].dump() + "\n";
      human += fmt::format("  one tracking step (controller + odometry): {:.0f} ns", r["step_ns"].get<double>());
      out.emit(r, human);
    };
  });
}

void add_bench_jump(CLI::App* bench, Output& out, std::function<void()>& run) {
  auto jopts = std::make_shared<bench::JumpBenchOptions>();
  auto jurdf = std::make_shared<DataFile>(kRobotModel);
  CLI::App* jump = bench->add_subcommand("jump", "jump planning: ours vs plain OMPL RRT-Connect, without and with simplifyMax, on the same queries");
  jump->add_option("--count", jopts->count, "queries")->capture_default_str()->check(CLI::Range(1, 100000));
  jump->add_option("--seed", jopts->seed, "query seed")->capture_default_str();
  add_data_option(*jump, "--urdf", *jurdf, "robot model");
  jump->callback([jopts, jurdf, &out, &run] {
    run = [jopts, jurdf, &out] {
      jopts->urdf = jurdf->path();
      const nlohmann::json r = bench::bench_jump(*jopts);
      std::string human = fmt::format("jump, {} queries:\n", r["queries"].get<int>());
      for (const char* m : {"ours", "plain", "plain_simplify_max"})
        human += fmt::format("  {:18} solved {:.3f}, valid {:.3f}, median {:.1f} ms, p95 {:.1f} ms, length {:.2f} rad\n", m,
                             r[m]["success_rate"].get<double>(), r[m]["valid_rate"].get<double>(), r[m]["median_ms"].get<double>(),
                             r[m]["p95_ms"].get<double>(), r[m]["path_length_rad"].get<double>());
      out.emit(r, human);
    };
  });
}

void add_bench_ik(CLI::App* bench, Output& out, std::function<void()>& run) {
  auto iopts = std::make_shared<bench::IkBenchOptions>();
  auto iurdf = std::make_shared<DataFile>(kRobotModel);
  CLI::App* ik = bench->add_subcommand("ik", "TRAC-IK protocol: ours vs KDL NR_JL on FK poses of random joint vectors");
  ik->add_option("--count", iopts->count, "queries")->capture_default_str()->check(CLI::Range(1, 10000000));
  ik->add_option("--seed", iopts->seed, "joint-vector seed")->capture_default_str();
  ik->add_option("--attempts", iopts->attempts, "ours: IK attempts per query")->capture_default_str()->check(CLI::Range(1, 100000000));
  ik->add_option("--time-limit-ms", iopts->time_limit_ms, "KDL with restarts: time per query")->capture_default_str()->check(CLI::Range(0.01, 1000.0));
  ik->add_option("--standing", iopts->standing, "a: chain from foot A, b: the reversed chain")->capture_default_str();
  add_data_option(*ik, "--urdf", *iurdf, "robot model");
  ik->callback([iopts, iurdf, &out, &run] {
    run = [iopts, iurdf, &out] {
      iopts->urdf = iurdf->path();
      const nlohmann::json r = bench::bench_ik(*iopts);
      std::string human = fmt::format("ik, {} queries, standing foot {}, ours {} attempts, KDL restarts {} ms, tolerance {}:\n",
                                      iopts->count, iopts->standing, iopts->attempts, iopts->time_limit_ms, iopts->tolerance);
      for (const char* m : {"ours", "kdl", "kdl_restarts"})
        human += fmt::format("  {:13} success {:.4f}  median {:.1f} us  mean {:.1f} us\n", m, r[m]["success_rate"].get<double>(),
                             r[m]["median_us"].get<double>(), r[m]["mean_us"].get<double>());
      out.emit(r, human);
    };
  });
}

}  // namespace

void add_bench_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  add_bench_render(bench, out, run);
  add_bench_perception(bench, out, run);
  add_bench_sim(bench, out, run);
  add_bench_control(bench, out, run);
  add_bench_jump(bench, out, run);
  add_bench_ik(bench, out, run);
}

}  // namespace ara::app
