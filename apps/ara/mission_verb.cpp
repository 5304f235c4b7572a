// ara mission: the autonomous mission (ara::mission's executive) on the MuJoCo robot in a world,
// evaluated against the truth: report.json, pictures and plots in --out.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/inspection/segnet.hpp"
#include "ara/mission/executive.hpp"
#include "ara/world/world.hpp"
#include "cli.hpp"
#include "generated.hpp"
#include "mission_run.hpp"
#include "plot.hpp"
#ifdef ARA_WITH_ROS
#include "ara_ros/bag_record.hpp"
#endif

namespace ara::app {

namespace {

void write_mission_plots(const std::string& path, const bench::MissionRun& run) {
  Series mode{"mode (0 start, 1 localise, 2 perceive, 3 mobile, 4 inch-worm, 5 hold, 6 done)", {}, {}, 0};
  Series ga{"foot A array gap (mm)", {}, {}, 0}, gb{"foot B array gap (mm)", {}, {}, 1}, loc{"localisation error (mm)", {}, {}, 2};
  for (const auto& s : run.samples) {
    mode.x.push_back(s.t), mode.y.push_back(s.mode);
    ga.x.push_back(s.t), ga.y.push_back(std::min(s.gap_a_mm, 10.0));
    gb.x.push_back(s.t), gb.y.push_back(std::min(s.gap_b_mm, 10.0));
    if (s.localization_error_mm >= 0) loc.x.push_back(s.t), loc.y.push_back(s.localization_error_mm);
  }
  write_plot(path, {{mode}, {ga, gb}, {loc}}, {"mode over robot time (s)", "magnet gaps (mm, capped at 10)", "localisation error, both feet down (mm)"},
             {false, false, false});
}

}  // namespace

void add_mission_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct Args {
    std::string world, out_dir, goal, bag;
    std::vector<double> start;
    std::vector<std::string> faults;
    bench::MissionRunOptions o;
    DataFile urdf{kRobotModel}, robot{kRobotFacts}, model{kSegModel};
    int threads = 0;
    std::uint64_t generated = 0;
    int batch = 0;
    double max_time = 0;  // 0: mission.executive.max_sim_time_s
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("mission", "the autonomous mission on the simulated robot: perceive, drive and inspect, jump, on to the next member");
  CLI::Option* world_opt = cmd->add_option("--world", a->world, "world file (worlds/*.yaml)");
  CLI::Option* gen_opt = cmd->add_option("--generated", a->generated, "a generated structure of this seed instead of a world file (docs/mission.md)");
  CLI::Option* batch_opt = cmd->add_option("--batch", a->batch, "N generated structures (seeds --seed .. --seed + N - 1), one mission each, and their statistics")
                               ->check(CLI::Range(1, 100000));
  world_opt->excludes(gen_opt)->excludes(batch_opt);
  gen_opt->excludes(batch_opt);
  cmd->add_option("--start", a->start, "foot A's start: X Y YAW (world m, rad) on a level member (default: the world file's first level member, at its end)")->expected(3);
  cmd->add_option("--goal", a->goal, "a member to reach (default: visit every member the route reaches)");
  cmd->add_option("--seed", a->o.seed, "sensor noise, as-built error and planner seed")->capture_default_str();
  cmd->add_option("--fault", a->faults, "inject kind[:foot|:joint][:value][@time] (as ara sim)");
  cmd->add_option("--as-built", a->o.as_built_m, "m: the drawing's members are off the built ones by up to this")->capture_default_str();
  cmd->add_option("--max-time", a->max_time, "s of robot time before the mission is aborted (default: mission.executive.max_sim_time_s)")->check(CLI::Range(1.0, 1e5));
  cmd->add_option("--out", a->out_dir, "directory for report.json, top.png, oblique.png, timeline.png, storyboard_jumpN.png and mission.mp4")->required();
  cmd->add_option("--bag", a->bag, "record the mission's ROS topics (docs/ros.md) into this bag (built with ROS; not with --batch)");
  add_data_option(*cmd, "--urdf", a->urdf, "robot model");
  add_data_option(*cmd, "--robot", a->robot, "robot facts");
  add_data_option(*cmd, "--model", a->model, "segmentation model");
  add_threads_option(*cmd, a->threads);
  cmd->callback([a, &out, &run, world_opt, gen_opt, batch_opt] {
    if (!world_opt->count() && !gen_opt->count() && !batch_opt->count()) throw CLI::ValidationError("ara mission: give --world, --generated or --batch");
    run = [a, &out] {
      inspection::set_inference_threads(a->threads);
      if (!a->start.empty()) a->o.start = Eigen::Vector3d(a->start[0], a->start[1], a->start[2]);
      if (!a->goal.empty()) a->o.goal = a->goal;
      for (const auto& f : a->faults) a->o.faults.push_back(sim::parse_fault(f));
      a->o.out_dir = a->out_dir;
      a->o.progress = true;
      a->o.mission = config().mission_params();
      if (a->max_time > 0) a->o.mission.max_sim_time_s = a->max_time;
      a->o.drawing = config().mission.drawing;
      a->o.sim = config().sim_params();
      const kinematics::RobotModel robot = kinematics::load_robot_model(a->urdf.path());
      const core::RobotFacts facts = core::load_robot_facts(a->robot.path());
      const inspection::Segmenter model = inspection::Segmenter::load(a->model.path());
      if (a->batch > 0) {
        if (!a->bag.empty()) throw core::InputError("mission: --bag records one mission, not a --batch");
        // One mission per generated structure, seeds seed .. seed + N - 1, each in out/gen_<seed>.
        const std::uint64_t first = a->o.seed;
        a->o.progress = false;
        std::vector<nlohmann::json> runs;
        for (int i = 0; i < a->batch; ++i) {
          bench::MissionRunOptions o = a->o;
          o.seed = first + static_cast<std::uint64_t>(i);
          o.out_dir = (std::filesystem::path(a->out_dir) / fmt::format("gen_{}", o.seed)).string();
          bench::MissionRun r = bench::run_mission(bench::generated_world(o.seed), robot, facts, &model, o);
          r.report["world"] = fmt::format("generated {}", o.seed);
          std::fprintf(stderr, "[batch] %d/%d seed %llu: %s %s\n", i + 1, a->batch, static_cast<unsigned long long>(o.seed),
                       r.report["status"].get<std::string>().c_str(), r.report["reason"].get<std::string>().substr(0, 100).c_str());
          runs.push_back(std::move(r.report));
        }
        const nlohmann::json summary = bench::batch_summary(runs);
        std::filesystem::create_directories(a->out_dir);
        std::ofstream(std::filesystem::path(a->out_dir) / "batch.json") << summary.dump(2) << "\n";
        out.emit(summary, bench::batch_text(summary));
        return;
      }
      const world::World w = a->world.empty() ? bench::generated_world(a->generated) : world::load_world(a->world);
      std::unique_ptr<bench::MissionWatcher> bag;
      if (!a->bag.empty()) {
#ifdef ARA_WITH_ROS
        bag = ros_bridge::record_mission(a->bag, a->urdf.path(), a->o.sim.camera ? a->o.sim.camera->intrinsics : world::CameraModel{}.intrinsics);
        a->o.watcher = bag.get();
#else
        throw core::InputError("mission --bag: this ara was built without ROS (ARA_ROS=OFF or the ROS packages were missing; scripts/install-deps.sh installs them)");
#endif
      }
      bench::MissionRun r = bench::run_mission(w, robot, facts, &model, a->o);
      bag.reset();  // the bag is closed before the report says the mission ended
      write_mission_plots((std::filesystem::path(a->out_dir) / "timeline.png").string(), r);
      r.report["world"] = a->world.empty() ? fmt::format("generated {}", a->generated) : a->world;
      std::string human = fmt::format("mission {} ({}): jumps {}/{}, robot time {:.1f} s in {:.1f} s wall ({:.1f}x real time), localisation median {:.1f} mm\n",
                                      r.report["status"].get<std::string>(), r.report["reason"].get<std::string>(),
                                      r.report["jumps"]["succeeded"].get<int>(), r.report["jumps"]["attempted"].get<std::size_t>(),
                                      r.report["sim_time_s"].get<double>(), r.report["wall_time_s"].get<double>(),
                                      r.report["realtime_factor"].get<double>(), r.report["localization_error_mm"]["median"].get<double>());
      for (const auto& m : r.report["members"])
        human += fmt::format("  {:<22} {:<8} coverage {:5.1f} %  defect IoU {}\n", m["name"].get<std::string>(),
                             m["visited"].get<bool>() ? "visited" : "-", 100 * m["coverage"].get<double>(),
                             m["defect_iou"].is_null() ? "-" : fmt::format("{:.3f}", m["defect_iou"].get<double>()));
      human += "  report and pictures: " + a->out_dir;
      out.emit(r.report, human);
    };
  });
}

}  // namespace ara::app
