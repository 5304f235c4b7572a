// ara sim: the robot in MuJoCo on a world's steel, one scenario with a known answer, and what happened.
#include <fstream>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/sim/scenarios.hpp"
#include "ara/world/world.hpp"
#include "cli.hpp"
#include "plot.hpp"

namespace ara::app {

nlohmann::json scenario_json(const sim::ScenarioResult& r) {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : r.events) events.push_back({{"t", e.t}, {"what", e.what}});
  nlohmann::json j = {{"scenario", r.scenario},
                      {"status", sim::to_string(r.status)},
                      {"reason", r.reason},
                      {"fell", r.fall.fell},
                      {"fall", r.fall.fell ? nlohmann::json{{"time_s", r.fall.time_s}, {"cause", r.fall.cause}} : nlohmann::json(nullptr)},
                      {"sim_time_s", r.sim_time_s},
                      {"wall_time_s", r.wall_time_s},
                      {"realtime_factor", r.realtime_factor},
                      {"max_displacement_mm", {r.max_displacement_mm[0], r.max_displacement_mm[1]}},
                      {"peak_kinetic_j", r.peak_kinetic_j},
                      {"potential_gain_j", r.potential_gain_j},
                      {"peak_contact_n", r.peak_contact_n},
                      {"peak_joint_torque_nm", std::vector<double>(r.peak_torque_nm.data(), r.peak_torque_nm.data() + 6)},
                      {"events", events}};
  if (r.scenario == "drive")
    j["drive"] = {{"commanded_m", r.commanded_m}, {"travelled_m", r.travelled_m}, {"odometry_m", r.odometry_m},
                  {"odometry_error_mm", r.odometry_error_mm}};
  if (r.scenario == "jump")
    j["jump"] = {{"tracking_rms_rad", r.tracking_rms_rad},   {"tracking_max_rad", r.tracking_max_rad},
                 {"landing_error_mm", r.landing_error_mm},   {"landing_error_deg", r.landing_error_deg},
                 {"follower_error_mm", r.follower_error_mm}, {"follower_error_deg", r.follower_error_deg},
                 {"min_standing_adhesion_n", r.min_standing_adhesion_n}};
  return j;
}

void add_sim_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct Args {
    std::string world, scenario = "park-wall", plot, mjcf;
    std::uint64_t seed = 1;
    std::vector<std::string> faults;
    double duration = 0, switch_at = -1, distance = 1.0;
    std::vector<double> standing, targets;
    DataFile urdf{kRobotModel}, robot{kRobotFacts};
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("sim", "the robot in MuJoCo on a world's steel: park-wall, cantilever, drive or jump");
  cmd->add_option("--world", a->world, "world file (worlds/*.yaml)")->required();
  cmd->add_option("--scenario", a->scenario, "park-wall, cantilever, drive, jump")->capture_default_str();
  cmd->add_option("--seed", a->seed, "sensor-noise and planner seed")->capture_default_str();
  cmd->add_option("--fault", a->faults, "inject kind[:foot|:joint][:value][@time], e.g. magnet_weak:a:0.3@2, sensor_stuck:b:left@1");
  cmd->add_option("--duration", a->duration, "s of simulated time after settling (0: the scenario's own)")->capture_default_str();
  cmd->add_option("--switch-at", a->switch_at,
                  "park-wall: release both arrays at this time (s after settling); cantilever: set the touched array untouched")
      ->capture_default_str();
  cmd->add_option("--distance", a->distance, "drive: m to drive")->capture_default_str();
  add_pose_option(*cmd, "--standing", a->standing, "jump: foot A's sole in the world (default: the paper's jump on two_slabs)");
  cmd->add_option("--target", a->targets, "jump: a landing pose for foot B, X Y Z QX QY QZ QW (world; repeat for more)")->expected(7)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--plot", a->plot, "magnet gaps, adhesion, displacement and tracking over time (PNG)");
  cmd->add_option("--mjcf", a->mjcf, "also write the MuJoCo model the scenario ran (generated; the robot where it started)");
  add_data_option(*cmd, "--urdf", a->urdf, "robot model");
  add_data_option(*cmd, "--robot", a->robot, "robot facts");
  cmd->callback([a, &out, &run] {
    run = [a, &out] {
      const world::World w = world::load_world(a->world);
      const kinematics::RobotModel robot = kinematics::load_robot_model(a->urdf.path());
      const core::RobotFacts facts = core::load_robot_facts(a->robot.path());
      sim::ScenarioOptions o;
      o.sim = config().sim_params();
      o.scenario = sim::scenario_from_string(a->scenario);
      o.seed = a->seed;
      for (const auto& f : a->faults) o.faults.push_back(sim::parse_fault(f));
      o.duration_s = a->duration;
      o.switch_at_s = a->switch_at;
      o.drive_distance_m = a->distance;
      if (!a->standing.empty()) o.standing = core::pose_from_7(a->standing);
      if (a->targets.size() % 7 != 0) throw core::InputError(fmt::format("sim: --target takes 7 numbers each, got {}", a->targets.size()));
      for (std::size_t i = 0; i < a->targets.size(); i += 7) o.targets.push_back(core::pose_from_7(std::span<const double>(a->targets).subspan(i, 7)));
      const sim::ScenarioResult r = sim::run_scenario(w, robot, facts, o);
      if (!a->mjcf.empty()) {
        std::ofstream file(a->mjcf);
        file << r.mjcf;
        if (!file) throw core::InputError(fmt::format("sim: cannot write {}", a->mjcf));
      }
      if (!a->plot.empty()) {
        Series ga{"array A gap (mm)", {}, {}, 0}, gb{"array B gap (mm)", {}, {}, 1}, fa{"pull on A (N)", {}, {}, 0}, fb{"pull on B (N)", {}, {}, 1};
        Series da{"foot A (mm)", {}, {}, 0}, db{"foot B (mm)", {}, {}, 1}, te{"max |reference - joint| (mrad)", {}, {}, 3};
        for (const auto& s : r.samples) {
          ga.x.push_back(s.t), ga.y.push_back(s.gap_a_mm), gb.x.push_back(s.t), gb.y.push_back(s.gap_b_mm);
          fa.x.push_back(s.t), fa.y.push_back(s.adhesion_a_n), fb.x.push_back(s.t), fb.y.push_back(s.adhesion_b_n);
          da.x.push_back(s.t), da.y.push_back(s.displacement_a_mm), db.x.push_back(s.t), db.y.push_back(s.displacement_b_mm);
          te.x.push_back(s.t), te.y.push_back(1e3 * s.tracking_error_rad);
        }
        write_plot(a->plot, {{ga, gb}, {fa, fb}, {da, db}, {te}},
                   {fmt::format("{} ({}): magnet array gaps over time (s)", r.scenario, sim::to_string(r.status)), "magnets' pull on each foot (N)",
                    "each foot's displacement from where it settled (mm)", "arm tracking error (mrad)"},
                   {false, false, false, false});
      }
      std::string what = fmt::format("feet moved {:.3f} / {:.3f} mm", r.max_displacement_mm[0], r.max_displacement_mm[1]);
      if (r.scenario == "drive")
        what = fmt::format("drove {:.4f} m of {:.4f} m commanded, the encoders say {:.4f} m ({:.1f} mm apart)", r.travelled_m, r.commanded_m,
                           r.odometry_m, r.odometry_error_mm);
      if (r.scenario == "jump" && r.landing_error_mm >= 0)
        what = fmt::format("tracking within {:.1f} mrad; foot B landed {:.2f} mm / {:.2f} deg from FK of the plan, foot A followed to {:.2f} mm",
                           1e3 * r.tracking_max_rad, r.landing_error_mm, r.landing_error_deg, r.follower_error_mm);
      out.emit(scenario_json(r), fmt::format("{}: {}{} after {:.2f} s simulated ({:.1f}x real time); {}", r.scenario, sim::to_string(r.status),
                                             r.reason.empty() ? "" : " (" + r.reason + ")", r.sim_time_s, r.realtime_factor, what));
    };
  });
}

}  // namespace ara::app
